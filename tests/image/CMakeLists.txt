# scripts/image.sh's lock (two runs at once): no image is built, so it runs with the Release
# ctests; the image's own tests (test_image.py) run inside scripts/image.sh.
add_test(NAME image_lock COMMAND ${JP_E2E_PYTHON} -m unittest -v test_image_lock
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(image_lock PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 1200)
