add_subdirectory(geometry)

add_library(egotwin_twin
  bullet_world.cc
  collision_audit.cc
  collision_geometry.cc
  convex_decomposition.cc
  decomposition_cache.cc
  hand_contact.cc
  hand_poses.cc
  hand_skeleton.cc
  human_hand.cc
  kinematic_chain.cc
  kinematics.cc
  mesh.cc
  model_path.cc
  pose_repair.cc
  robot_config.cc
  robot_description.cc
  robot_model.cc
  self_collision.cc
  task_scene.cc
  urdf_loader.cc
  urdf_writer.cc
  atomic_file.cc
  base64.cc
  yaml_file.cc
)
target_include_directories(egotwin_twin PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egotwin_twin
  PUBLIC Eigen3::Eigen egotwin_geometry
  PRIVATE PkgConfig::BULLET PkgConfig::URDFDOM assimp::assimp yaml-cpp tinyxml2::tinyxml2)
