# JSON <-> model mapping and validation.
file(GLOB JP_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(jp_api STATIC ${JP_API_SOURCES})
target_link_libraries(jp_api PUBLIC jp_core nlohmann_json::nlohmann_json)
# The physics verdict (options.simulate); Bullet stays private to jp_sim.
target_link_libraries(jp_api PUBLIC jp_sim)
# VMAC order.xml / packlist.xml (api/vmac_xml.cpp only).
find_package(LibXml2 REQUIRED)
target_link_libraries(jp_api PRIVATE LibXml2::LibXml2)
# items[].shape.mesh: OpenSSL decodes the base64, CGAL's IO reads the mesh (api/mesh_io.cpp).
target_link_libraries(jp_api PRIVATE OpenSSL::Crypto CGAL::CGAL)
# The robot executor: cells, events and the execute use case (cell_json, execution_json,
# execute_plan), and options.cell's reach (cell_reach) from its kinematics.
target_link_libraries(jp_api PUBLIC jp_executor)
