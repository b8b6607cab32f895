add_subdirectory(mvn)
add_subdirectory(cspace)
add_subdirectory(geometry)
add_subdirectory(validation)
