# planner: hands, candidate generation and the OMPL grasp search (issue 4). Joins geometry and
# quality. Sources are added here as they land.
