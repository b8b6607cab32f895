add_subdirectory(mvn)
