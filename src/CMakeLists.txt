# The core library: pure computation on maps and frames. No DDS, no HTTP.
add_library(hopnav_core
  hopnav/config/json_reader.cpp
  hopnav/config/hop_config.cpp
  hopnav/geo/georaster.cpp
  hopnav/geo/map.cpp
  hopnav/geo/map_builder.cpp
  hopnav/geo/map_options.cpp
  hopnav/features/hog_options.cpp
  hopnav/features/hog_weights.cpp
  hopnav/features/hog_lookup.cpp
  hopnav/features/window_descriptor.cpp
  hopnav/features/hog_cache_options.cpp
  hopnav/features/hog_tile_cache.cpp
  hopnav/features/descriptor_distance.cpp
  hopnav/search/particle_search_options.cpp
  hopnav/search/particle_search.cpp
  hopnav/search/search_scores.cpp
  hopnav/search/global_search.cpp
  hopnav/search/global_search_options.cpp
  hopnav/search/registrar.cpp
  hopnav/search/ncc_search.cpp
  hopnav/search/feature_search.cpp
  hopnav/search/correlation_signal.cpp
  hopnav/pipeline/input_queue.cpp
  hopnav/pipeline/pipeline_options.cpp
  hopnav/pipeline/localizer_pipeline.cpp
  hopnav/telemetry/flight_record.cpp
  hopnav/telemetry/flight_log.cpp
  hopnav/telemetry/flight_log_options.cpp
  hopnav/geo/tile_renderer.cpp
  hopnav/geo/map_writer.cpp
  hopnav/geo/map_cache.cpp
  hopnav/eval/crop_trials.cpp
  hopnav/eval/evaluator.cpp
  hopnav/eval/plots.cpp
  hopnav/sim/scenario.cpp
  hopnav/sim/trajectory.cpp
  hopnav/frame/camera_model.cpp
  hopnav/frame/frame_rectifier.cpp
  hopnav/motion/lucas_kanade.cpp
  hopnav/motion/feature_tracker.cpp
  hopnav/motion/translation.cpp
  hopnav/localizer/localizer_options.cpp
  hopnav/localizer/sensor_buffer.cpp
  hopnav/localizer/reinit_policy.cpp
  hopnav/localizer/reasons.cpp
  hopnav/localizer/matcher.cpp
  hopnav/localizer/matchers/hop_matcher.cpp
  hopnav/localizer/matchers/ncc_matcher.cpp
  hopnav/localizer/matchers/feature_matcher.cpp
  hopnav/localizer/localizer.cpp
  hopnav/sim/frame_renderer.cpp
  hopnav/sim/photometric.cpp
  hopnav/sim/sensors.cpp
  hopnav/sim/dataset.cpp
  hopnav/sim/placement.cpp
  hopnav/sim/simulator.cpp
  hopnav/sim/dataset_timeline.cpp
  hopnav/sim/mosaic.cpp
)
target_include_directories(hopnav_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(hopnav_core
  PUBLIC ${OpenCV_LIBS} nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads
  PRIVATE GDAL::GDAL)
target_compile_definitions(hopnav_core PUBLIC HOPNAV_SOURCE_DIR="${HOPNAV_SOURCE_DIR}")

add_executable(hop-locate apps/hop_locate.cpp apps/cli_args.cpp)
target_link_libraries(hop-locate PRIVATE hopnav_core)

add_executable(hop-demo apps/hop_demo.cpp apps/cli_args.cpp)
target_link_libraries(hop-demo PRIVATE hopnav_core)

add_executable(hop-make-large-map apps/hop_make_large_map.cpp apps/cli_args.cpp)
target_link_libraries(hop-make-large-map PRIVATE hopnav_core)

add_executable(hop-sim apps/hop_sim.cpp apps/cli_args.cpp)
target_link_libraries(hop-sim PRIVATE hopnav_core)

add_executable(hop-sim-preview apps/hop_sim_preview.cpp apps/cli_args.cpp)
target_link_libraries(hop-sim-preview PRIVATE hopnav_core)

add_executable(hop-eval apps/hop_eval.cpp apps/cli_args.cpp)
target_link_libraries(hop-eval PRIVATE hopnav_core)
