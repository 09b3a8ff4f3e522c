format: mrl-1
fps: 30
frame: camera_color_optical_frame
base_frame: base_link
base_T_camera:
  translation: [-0.35, 0, 0.65]
  rotation_xyzw: [-0.541675, 0.541675, -0.454519, 0.454519]
camera: {width: 1280, height: 800, fx: 640, fy: 640, cx: 640, cy: 400}
objects:
- name: milk
  position: [0.55, 0.3048, 0.12]
  affordance: neutral
  size: [0.1, 0.1, 0.24]
- name: banana
  position: [0.55, 0, 0.02]
  affordance: flexion
  size: [0.07, 0.18, 0.04]
- name: cereal
  position: [0.55, -0.3048, 0.14]
  affordance: both
  size: [0.07, 0.19, 0.28]
