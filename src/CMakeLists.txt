# The library, as targets that show the architecture. None of them speaks DDS
# or HTTP (node/ adapts them).
find_package(Threads REQUIRED)

# The computation on maps and frames: georeferenced maps in memory, HOG,
# the searches, rectification, optical flow, the localiser and its pipeline,
# and the configuration. It reads rasters and JSON; it writes no files.
add_library(hopnav_core
  hopnav/config/flight_log_options.cpp
  hopnav/config/hop_config.cpp
  hopnav/config/json_reader.cpp
  hopnav/features/cfog.cpp
  hopnav/features/cfog_map_cache.cpp
  hopnav/features/descriptor_distance.cpp
  hopnav/features/hog_cache_options.cpp
  hopnav/features/hog_lookup.cpp
  hopnav/features/hog_options.cpp
  hopnav/features/hog_tile_cache.cpp
  hopnav/features/hog_weights.cpp
  hopnav/features/window_descriptor.cpp
  hopnav/frame/camera_model.cpp
  hopnav/frame/frame_rectifier.cpp
  hopnav/geo/georaster.cpp
  hopnav/geo/tile_folder.cpp
  hopnav/geo/map.cpp
  hopnav/geo/terrain.cpp
  hopnav/geo/map_options.cpp
  hopnav/geo/tile_renderer.cpp
  hopnav/localizer/cfog_map_levels.cpp
  hopnav/localizer/localizer.cpp
  hopnav/localizer/localizer_options.cpp
  hopnav/localizer/matcher.cpp
  hopnav/localizer/matching_geometry.cpp
  hopnav/localizer/matchers/cfog_matcher.cpp
  hopnav/localizer/matchers/feature_matcher.cpp
  hopnav/localizer/matchers/hop_matcher.cpp
  hopnav/localizer/matchers/ncc_matcher.cpp
  hopnav/localizer/reasons.cpp
  hopnav/localizer/reinit_policy.cpp
  hopnav/localizer/flow_scale.cpp
  hopnav/localizer/relief_drift.cpp
  hopnav/localizer/uncertainty.cpp
  hopnav/localizer/global_searcher.cpp
  hopnav/localizer/height_searcher.cpp
  hopnav/localizer/search_worker.cpp
  hopnav/localizer/search_worker_options.cpp
  hopnav/localizer/sensor_buffer.cpp
  hopnav/motion/feature_tracker.cpp
  hopnav/motion/lucas_kanade.cpp
  hopnav/motion/translation.cpp
  hopnav/pipeline/input_queue.cpp
  hopnav/pipeline/localizer_pipeline.cpp
  hopnav/pipeline/pipeline_options.cpp
  hopnav/search/correlation_signal.cpp
  hopnav/search/feature_search.cpp
  hopnav/search/global_search.cpp
  hopnav/search/map_pyramid.cpp
  hopnav/search/global_search_options.cpp
  hopnav/search/ncc_search.cpp
  hopnav/search/particle_search.cpp
  hopnav/search/particle_search_options.cpp
  hopnav/search/peak_covariance.cpp
  hopnav/search/registrar.cpp
  hopnav/search/search_scores.cpp
)
target_include_directories(hopnav_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hopnav_core
  PUBLIC ${OpenCV_LIBS} nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads
  PRIVATE GDAL::GDAL)
target_compile_definitions(hopnav_core PUBLIC HOPNAV_SOURCE_DIR="${HOPNAV_SOURCE_DIR}")

# Maps from raster files (GDAL warper, mosaics) and their files on disk: the
# memory-mapped map cache and the GeoTIFF writer.
add_library(hopnav_maps
  hopnav/geo/map_builder.cpp
  hopnav/geo/map_ingest.cpp
  hopnav/geo/output_file.cpp
  hopnav/geo/strip_warper.cpp
  hopnav/geo/strip_remapper.cpp
  hopnav/geo/source_raster.cpp
  hopnav/geo/terrain_io.cpp
  hopnav/geo/map_cache.cpp
  hopnav/geo/map_writer.cpp
)
target_link_libraries(hopnav_maps PUBLIC hopnav_core PRIVATE GDAL::GDAL)

# The flight simulator: scenarios, trajectories, rendering, sensor noise, datasets.
add_library(hopnav_sim
  hopnav/sim/dataset.cpp
  hopnav/sim/dataset_timeline.cpp
  hopnav/sim/frame_renderer.cpp
  hopnav/sim/frame_timing.cpp
  hopnav/sim/motion_blur.cpp
  hopnav/sim/noise_profile.cpp
  hopnav/sim/synthetic_terrain.cpp
  hopnav/sim/canopy.cpp
  hopnav/sim/mosaic.cpp
  hopnav/sim/photometric.cpp
  hopnav/sim/placement.cpp
  hopnav/sim/scenario.cpp
  hopnav/sim/sensors.cpp
  hopnav/sim/simulator.cpp
  hopnav/sim/trajectory.cpp
)
target_link_libraries(hopnav_sim PUBLIC hopnav_maps)

# The evaluator: methods side by side on a dataset, crop trials, plots.
add_library(hopnav_eval
  hopnav/eval/crop_trials.cpp
  hopnav/eval/evaluator.cpp
  hopnav/eval/plots.cpp
)
target_link_libraries(hopnav_eval PUBLIC hopnav_sim)

# What a flight leaves: the in-memory flight record and the flight log files.
add_library(hopnav_telemetry
  hopnav/telemetry/flight_log.cpp
  hopnav/telemetry/flight_record.cpp
)
target_link_libraries(hopnav_telemetry PUBLIC hopnav_core)

# Command-line arguments for every program.
add_library(hopnav_cli hopnav/cli/args.cpp hopnav/cli/huge_pages.cpp)
target_include_directories(hopnav_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(hopnav_program name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hopnav_cli ${ARGN})
endfunction()

hopnav_program(hop-locate apps/hop_locate.cpp hopnav_maps)
hopnav_program(hopnav-map apps/hopnav_map.cpp hopnav_maps)
hopnav_program(hop-demo apps/hop_demo.cpp hopnav_eval)
hopnav_program(hop-make-large-map apps/hop_make_large_map.cpp hopnav_sim)
hopnav_program(hop-sim apps/hop_sim.cpp hopnav_sim)
hopnav_program(hop-sim-preview apps/hop_sim_preview.cpp hopnav_eval)
hopnav_program(hop-eval apps/hop_eval.cpp hopnav_eval)
