# geometry: meshes (assimp), mass properties, surface sampling, FCL proximity. Knows nothing of
# grasps. Sources are added here as they land (issue 3).
