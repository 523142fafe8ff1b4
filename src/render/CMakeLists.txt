# Headless video: OpenGL contexts (libOSMesa, or libEGL when chosen, loaded with dlopen on the
# first video: only the header of OSMesa is needed here), the MuJoCo scene with overlays, and
# H.264/MP4 encoding on a second thread (libav, likewise loaded with dlopen: headers only).
add_library(phrisim_render
  gl_context.cc
  gl_context_osmesa.cc
  gl_context_egl.cc
  scene_renderer.cc
  strip_chart.cc
  mp4_encoder.cc
  progress_bar.cc
  video_recorder.cc)
target_include_directories(phrisim_render PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(phrisim_render
  PUBLIC phrisim_common phrisim_controllers Eigen3::Eigen
  PRIVATE mujoco::mujoco Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(phrisim_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS} ${LIBAV_INCLUDE_DIRS})
phrisim_warnings(phrisim_render)
