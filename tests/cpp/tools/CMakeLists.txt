# Small programs the Python over-the-wire tests drive (not unit tests themselves).
add_executable(openral_wire_probe wire_probe.cpp)
set_target_properties(openral_wire_probe PROPERTIES OUTPUT_NAME wire_probe)
target_link_libraries(openral_wire_probe PRIVATE openral::msgs openral::warnings)
add_executable(openral_graph_probe graph_probe.cpp)
set_target_properties(openral_graph_probe PROPERTIES OUTPUT_NAME graph_probe)
target_link_libraries(openral_graph_probe PRIVATE CycloneDDS::ddsc openral::warnings)
# LD_PRELOAD live-heap counter (bytes in malloc blocks now): the live-heap test and bench/soak.py.
add_library(openral_live_heap MODULE live_heap.c)
set_target_properties(openral_live_heap PROPERTIES PREFIX "" OUTPUT_NAME live_heap)
