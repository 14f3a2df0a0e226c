# lucent-view: the Qt 6 Widgets viewer. The widgets live in lucent_viewer (a static library the
# QTest suite links too); main.cpp only parses the command line. The viewer has no Q_OBJECT:
# signals are connected to lambdas, so only the QTest class (its tests are slots) needs moc.
if(LUCENT_FUZZ)
  return()  # the fuzz build instruments the readers; the viewer is not part of it
endif()

add_library(lucent_viewer STATIC
  render_view.cpp
  orientation_marker.cpp
  slice_view.cpp
  reslice_worker.cpp
  slice_layers.cpp
  measurements.cpp
  measurement_overlay.cpp
  measurement_table.cpp
  viewer_window.cpp
  viewer_measurements.cpp
  roi_stats_worker.cpp
  viewer_slices.cpp
  viewer_layout.cpp
  viewer_help.cpp
  recent_files.cpp
  viewer_loading.cpp
  viewer_layers.cpp
  viewer_fly.cpp
  viewer_denoise.cpp
  viewer_browser.cpp
  study_browser.cpp
  study_scan_worker.cpp
  oblique_mpr.cpp
  preset_gallery.cpp
  viewer_gallery.cpp
  denoise_panel.cpp
  denoise_worker.cpp
  fly_camera.cpp
  layers_panel.cpp
  viewer_app.cpp
  appearance_panel.cpp
  tf_editor.cpp
  crop_box.cpp
  crop_overlay.cpp
  viewer_crop.cpp
  viewer_mesh.cpp
  undo_stack.cpp
  viewer_undo.cpp
  tf_axis.cpp
  tf_editor_frame.cpp
  wheel_guard.cpp)
target_include_directories(lucent_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lucent_viewer PUBLIC lucent::lucent Qt6::Widgets PRIVATE lucent_warnings)
target_compile_features(lucent_viewer PUBLIC cxx_std_20)

add_executable(lucent-view main.cpp)
target_link_libraries(lucent-view PRIVATE lucent_viewer lucent_warnings)
lucent_warn_conversions(lucent_viewer lucent-view)
set_target_properties(lucent-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS lucent-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(LUCENT_BUILD_TESTS AND TARGET Qt6::Test)
  add_executable(lucent_viewer_tests tests/viewer_test.cpp)
  target_link_libraries(lucent_viewer_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  # The QTest class needs moc (its test functions are slots); nothing else does.
  set_target_properties(lucent_viewer_tests PROPERTIES AUTOMOC ON)
  add_dependencies(lucent_viewer_tests lucent-view)
  target_compile_definitions(lucent_viewer_tests PRIVATE
    LUCENT_VIEW_PATH="$<TARGET_FILE:lucent-view>"
    LUCENT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  enable_testing()
  if(TARGET lucent)
    add_dependencies(lucent_viewer_tests lucent)
    target_compile_definitions(lucent_viewer_tests PRIVATE LUCENT_CLI_PATH="$<TARGET_FILE:lucent>")
  endif()
  add_test(NAME viewer_tests COMMAND lucent_viewer_tests)
  # Loading (series of a file, series listing, scene reader options, geometry, progress) in
  # its own executable, so the two test files grow independently.
  add_executable(lucent_viewer_loading_tests tests/loading_test.cpp)
  target_link_libraries(lucent_viewer_loading_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  set_target_properties(lucent_viewer_loading_tests PROPERTIES AUTOMOC ON)
  if(TARGET lucent)
    add_dependencies(lucent_viewer_loading_tests lucent)
    target_compile_definitions(lucent_viewer_loading_tests PRIVATE LUCENT_CLI_PATH="$<TARGET_FILE:lucent>")
  endif()
  add_test(NAME viewer_loading_tests COMMAND lucent_viewer_loading_tests)
  # The layers (segmentation, overlay) of the slice views, their panel, files and scenes.
  add_executable(lucent_viewer_layers_tests tests/layers_test.cpp)
  target_link_libraries(lucent_viewer_layers_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  target_include_directories(lucent_viewer_layers_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  set_target_properties(lucent_viewer_layers_tests PROPERTIES AUTOMOC ON)
  add_dependencies(lucent_viewer_layers_tests lucent-view)
  target_compile_definitions(lucent_viewer_layers_tests PRIVATE
    LUCENT_VIEW_PATH="$<TARGET_FILE:lucent-view>")
  add_test(NAME viewer_layers_tests COMMAND lucent_viewer_layers_tests)
  # Fly mode (virtual endoscopy): the eye, its moves and turns, its marker on the slices.
  add_executable(lucent_viewer_fly_tests tests/fly_test.cpp)
  target_link_libraries(lucent_viewer_fly_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  set_target_properties(lucent_viewer_fly_tests PROPERTIES AUTOMOC ON)
  add_dependencies(lucent_viewer_fly_tests lucent-view)
  target_compile_definitions(lucent_viewer_fly_tests PRIVATE LUCENT_VIEW_PATH="$<TARGET_FILE:lucent-view>")
  add_test(NAME viewer_fly_tests COMMAND lucent_viewer_fly_tests)
  # A scene's fly-through: loaded into fly mode, stepped along, saved back, dropped.
  add_executable(lucent_viewer_scene_fly_tests tests/scene_fly_test.cpp)
  target_link_libraries(lucent_viewer_scene_fly_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  set_target_properties(lucent_viewer_scene_fly_tests PROPERTIES AUTOMOC ON)
  add_test(NAME viewer_scene_fly_tests COMMAND lucent_viewer_scene_fly_tests)
  # The segmentation in the 3D view.
  add_executable(lucent_viewer_segments_3d_tests tests/segments_3d_test.cpp)
  target_link_libraries(lucent_viewer_segments_3d_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  target_include_directories(lucent_viewer_segments_3d_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  set_target_properties(lucent_viewer_segments_3d_tests PROPERTIES AUTOMOC ON)
  add_test(NAME viewer_segments_3d_tests COMMAND lucent_viewer_segments_3d_tests)
  # Several segmentations at once: slices, 3D, panel, scenes, command line.
  add_executable(lucent_viewer_multi_segmentation_tests tests/multi_segmentation_test.cpp)
  target_link_libraries(lucent_viewer_multi_segmentation_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  target_include_directories(lucent_viewer_multi_segmentation_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  set_target_properties(lucent_viewer_multi_segmentation_tests PROPERTIES AUTOMOC ON)
  add_dependencies(lucent_viewer_multi_segmentation_tests lucent-view)
  target_compile_definitions(lucent_viewer_multi_segmentation_tests PRIVATE
    LUCENT_VIEW_PATH="$<TARGET_FILE:lucent-view>")
  add_test(NAME viewer_multi_segmentation_tests COMMAND lucent_viewer_multi_segmentation_tests)
  # The fused overlay in the 3D view.
  add_executable(lucent_viewer_overlay_3d_tests tests/overlay_3d_test.cpp)
  target_link_libraries(lucent_viewer_overlay_3d_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  target_include_directories(lucent_viewer_overlay_3d_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  set_target_properties(lucent_viewer_overlay_3d_tests PROPERTIES AUTOMOC ON)
  add_test(NAME viewer_overlay_3d_tests COMMAND lucent_viewer_overlay_3d_tests)
  # Speckle reduction: the panel, the worker, scenes and the command line.
  add_executable(lucent_viewer_denoise_tests tests/denoise_test.cpp)
  target_link_libraries(lucent_viewer_denoise_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  set_target_properties(lucent_viewer_denoise_tests PROPERTIES AUTOMOC ON)
  add_dependencies(lucent_viewer_denoise_tests lucent-view)
  target_compile_definitions(lucent_viewer_denoise_tests PRIVATE LUCENT_VIEW_PATH="$<TARGET_FILE:lucent-view>")
  add_test(NAME viewer_denoise_tests COMMAND lucent_viewer_denoise_tests)
  # Measurements, slab, cine, zoom and the corners of the slice views.
  add_executable(lucent_viewer_measurements_tests tests/measurements_test.cpp)
  target_link_libraries(lucent_viewer_measurements_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  set_target_properties(lucent_viewer_measurements_tests PROPERTIES AUTOMOC ON)
  add_dependencies(lucent_viewer_measurements_tests lucent-view)
  target_compile_definitions(lucent_viewer_measurements_tests PRIVATE
    LUCENT_VIEW_PATH="$<TARGET_FILE:lucent-view>")
  add_test(NAME viewer_measurements_tests COMMAND lucent_viewer_measurements_tests)
  # The workspace: orientation marker, layouts, recent files, help, the screenshot key.
  add_executable(lucent_viewer_workspace_tests tests/workspace_test.cpp)
  target_link_libraries(lucent_viewer_workspace_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  set_target_properties(lucent_viewer_workspace_tests PROPERTIES AUTOMOC ON)
  add_test(NAME viewer_workspace_tests COMMAND lucent_viewer_workspace_tests)
  # The study browser, the preset gallery and oblique MPR.
  add_executable(lucent_viewer_browse_tests tests/browse_test.cpp)
  target_link_libraries(lucent_viewer_browse_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
  set_target_properties(lucent_viewer_browse_tests PROPERTIES AUTOMOC ON)
  target_compile_definitions(lucent_viewer_browse_tests PRIVATE
    LUCENT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  add_test(NAME viewer_browse_tests COMMAND lucent_viewer_browse_tests)
  # The crop box in the views, undo/redo, the bigger transfer-function editor; polish: the
  # gaps closed after them (W/L undo, the rotation in scenes, ...).
  foreach(topic crop undo tf_editor polish)
    add_executable(lucent_viewer_${topic}_tests tests/${topic}_test.cpp)
    target_link_libraries(lucent_viewer_${topic}_tests PRIVATE lucent_viewer Qt6::Test lucent_warnings)
    set_target_properties(lucent_viewer_${topic}_tests PROPERTIES AUTOMOC ON)
    add_test(NAME viewer_${topic}_tests COMMAND lucent_viewer_${topic}_tests)
  endforeach()
  if(TARGET lucent)  # the crop saved in a scene, rendered by `lucent render --scene`
    add_dependencies(lucent_viewer_crop_tests lucent)
    target_compile_definitions(lucent_viewer_crop_tests PRIVATE LUCENT_CLI_PATH="$<TARGET_FILE:lucent>")
  endif()
  set(viewer_test_env "QT_QPA_PLATFORM=offscreen")
  if(LUCENT_SANITIZE)
    # Qt and fontconfig keep caches alive until exit; LeakSanitizer would call them leaks.
    list(APPEND viewer_test_env "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(viewer_tests viewer_loading_tests viewer_layers_tests viewer_fly_tests
    viewer_scene_fly_tests viewer_segments_3d_tests viewer_overlay_3d_tests viewer_denoise_tests
    viewer_multi_segmentation_tests viewer_measurements_tests
    viewer_workspace_tests viewer_browse_tests viewer_crop_tests viewer_undo_tests
    viewer_tf_editor_tests viewer_polish_tests PROPERTIES
    ENVIRONMENT "${viewer_test_env}"
    LABELS unit
    TIMEOUT 600)
endif()
