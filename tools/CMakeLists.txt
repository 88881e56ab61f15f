# One thin main() per executable; the work lives in lib/.
foreach(tool segment edt-build assemble-column simulate analyze synth-ct sweep check-files)
  add_subdirectory(${tool})
endforeach()
