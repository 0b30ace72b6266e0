# The SDK as a third party uses it: install lidarvo into a temporary prefix, build the example
# plugin out of tree with find_package(lvo_sdk), and load it through LVO_PLUGIN_PATH.
add_test(NAME sdk.out_of_tree_example
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(sdk.out_of_tree_example PROPERTIES LABELS sdk TIMEOUT 600)
