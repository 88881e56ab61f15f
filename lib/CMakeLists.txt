# One folder per layer; each depends only on those below it (../shared/STYLE.md).
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(image)
add_subdirectory(levelset)
add_subdirectory(cfd)
add_subdirectory(dem)
add_subdirectory(assembly)
add_subdirectory(coupling)
