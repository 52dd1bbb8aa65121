add_subdirectory(pdrnav)
