# One folder per layer; each depends only on those below it (../shared/STYLE.md).
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(image)
add_subdirectory(levelset)
