# chomp-bench scenarios on the paper's tabletop (bi_tabletop), written by
# `python -m chomp_lite.make_scenarios`: pick-and-place legs between pre-grasp poses
# where the person's wrist-to-target ellipsoid cuts the straight joint-space path;
# *_moving: the wrist advances 2 cm toward the target before each of 5 replans.
scenarios:
- name: bowl_to_milk_person_cereal
  start: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  goal: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.0048, 0.55]
      target: [0.55, -0.3048, 0.14]
- name: bowl_to_milk_person_cereal_moving
  start: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  goal: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.0048, 0.55]
      target: [0.55, -0.3048, 0.14]
  motion:
    wrist_step: [-0.0057, -0.0113, -0.0155]
    replans: 5
- name: milk_to_bowl_person_cereal
  start: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  goal: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.0048, 0.55]
      target: [0.55, -0.3048, 0.14]
- name: milk_to_bowl_person_cereal_moving
  start: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  goal: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.0048, 0.55]
      target: [0.55, -0.3048, 0.14]
  motion:
    wrist_step: [-0.0057, -0.0113, -0.0155]
    replans: 5
- name: bowl_to_banana_person_cereal
  start: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  goal: [-0.199781, -1.386538, 1.750586, -1.934845, -1.570796, -1.770577]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.1548, 0.55]
      target: [0.55, -0.3048, 0.14]
- name: bowl_to_banana_person_cereal_moving
  start: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  goal: [-0.199781, -1.386538, 1.750586, -1.934845, -1.570796, -1.770577]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.1548, 0.55]
      target: [0.55, -0.3048, 0.14]
  motion:
    wrist_step: [-0.0065, -0.0065, -0.0178]
    replans: 5
- name: banana_to_bowl_person_cereal
  start: [-0.199781, -1.386538, 1.750586, -1.934845, -1.570796, -1.770577]
  goal: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.1548, 0.55]
      target: [0.55, -0.3048, 0.14]
- name: banana_to_bowl_person_cereal_moving
  start: [-0.199781, -1.386538, 1.750586, -1.934845, -1.570796, -1.770577]
  goal: [-1.59264, -1.69433, 1.988204, -1.864671, -1.570796, -3.163437]
  obstacles:
  - ellipsoid:
      wrist: [0.7, -0.1548, 0.55]
      target: [0.55, -0.3048, 0.14]
  motion:
    wrist_step: [-0.0065, -0.0065, -0.0178]
    replans: 5
- name: milk_to_cereal_person_banana
  start: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  goal: [-0.680514, -1.206268, 0.892498, -1.257026, -1.570796, -2.25131]
  obstacles:
  - ellipsoid:
      wrist: [0.7, 0.0, 0.55]
      target: [0.55, 0.0, 0.02]
- name: milk_to_cereal_person_banana_moving
  start: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  goal: [-0.680514, -1.206268, 0.892498, -1.257026, -1.570796, -2.25131]
  obstacles:
  - ellipsoid:
      wrist: [0.7, 0.0, 0.55]
      target: [0.55, 0.0, 0.02]
  motion:
    wrist_step: [-0.0054, 0.0, -0.0192]
    replans: 5
- name: cereal_to_milk_person_banana
  start: [-0.680514, -1.206268, 0.892498, -1.257026, -1.570796, -2.25131]
  goal: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  obstacles:
  - ellipsoid:
      wrist: [0.7, 0.0, 0.55]
      target: [0.55, 0.0, 0.02]
- name: cereal_to_milk_person_banana_moving
  start: [-0.680514, -1.206268, 0.892498, -1.257026, -1.570796, -2.25131]
  goal: [0.331583, -1.235198, 1.038001, -1.373599, -1.570796, -1.239214]
  obstacles:
  - ellipsoid:
      wrist: [0.7, 0.0, 0.55]
      target: [0.55, 0.0, 0.02]
  motion:
    wrist_step: [-0.0054, 0.0, -0.0192]
    replans: 5
