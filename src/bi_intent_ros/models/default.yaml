format: bi-intent-model
version: 1
checksum: a877a2c8fb66ef2cb6e34575faf99566efdca8241bdee2cffa009df26d3c239d
model:
  kind: discrete_bn
  name: bayesian_intention
  modalities: [head, hand, velocity]
  objects: [milk, banana, cereal]
  alpha: 1.0
  feature_params: {gamma_h: 0.8726646259971648, gamma_v: 2.2689280275926285, velocity_window: 4, min_speed: 0.25, hand: right,
    head_method: auto}
  counts_shape: [3, 3, 3, 3]
  counts: [14.0, 0.0, 4.0, 78.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 4.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 7.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 19.0, 46.0, 24.0, 5.0, 0.0, 4.0, 0.0, 0.0, 0.0,
    0.0, 3.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0,
    0.0, 0.0, 0.0, 2.0, 0.0, 28.0, 0.0, 1.0, 81.0, 0.0, 0.0, 0.0]
