# Google Benchmark binaries: built, never run as tests.
