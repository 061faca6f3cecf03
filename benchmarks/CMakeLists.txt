add_subdirectory(linalg)
add_subdirectory(perm)
add_subdirectory(dem)
add_subdirectory(pack)
