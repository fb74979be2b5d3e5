# Reports of a replay and an audit, their charts, `inspect` and `inspect-log`.
add_library(egotwin_report
  audit_report.cc
  chart.cc
  inspect.cc
  inspect_log.cc
  mcap_writer.cc
  replay_mcap.cc
  audit_mcap.cc
  foxglove_messages.cc
  replay_report.cc
)
target_link_libraries(egotwin_report PUBLIC egotwin_pipeline)
# OpenCV's imgcodecs encodes the audit's charts as PNG (chart.cc).
target_link_libraries(egotwin_report PRIVATE egotwin_opencv)
