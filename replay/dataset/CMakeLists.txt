# Synthetic paired data: Parquet, MP4 and ALOHA HDF5 writers, the render job
# (images and video of a replay) and the dataset export. Rendering needs EGL
# (render/CMakeLists.txt); without it only the writers are built.
add_library(egotwin_dataset
  aloha_writer.cc
  arrow_schema.cc
  export_manifest.cc
  feature_stats.cc
  parquet_footer.cc
  parquet_format.cc
  parquet_reader.cc
  parquet_schema.cc
  parquet_writer.cc
  video_concat.cc
  video_writer.cc
)
target_link_libraries(egotwin_dataset PUBLIC egotwin_pipeline egotwin_render)
# HDF5's C library writes the ALOHA episodes (aloha_writer.cc), its headers
# private as in egotwin_log.
pkg_check_modules(LIBHDF5 REQUIRED IMPORTED_TARGET hdf5)
target_link_libraries(egotwin_dataset PRIVATE PkgConfig::LIBHDF5)
# FFmpeg's libraries encode the videos (video_writer.cc) and join them
# (video_concat.cc), private likewise.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
target_link_libraries(egotwin_dataset PRIVATE PkgConfig::LIBAV)
if(EGOTWIN_WITH_EGL)
  target_sources(egotwin_dataset PRIVATE dataset_export.cc episode_features.cc dataset_merge.cc lerobot_v30_meta.cc lerobot_v30_writer.cc
                                         lerobot_writer.cc render_job.cc)
endif()
# LeRobot's statistics reproduced rounding for rounding (feature_stats.cc):
# no fused multiply-adds.
set_source_files_properties(feature_stats.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
