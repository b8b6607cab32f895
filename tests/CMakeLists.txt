add_subdirectory(mvn)
add_subdirectory(cspace)
