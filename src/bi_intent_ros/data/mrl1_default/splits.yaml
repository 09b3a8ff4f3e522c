test: [banana_07, banana_08, banana_09, cereal_07, cereal_08, cereal_09, milk_06, milk_07, milk_08, milk_09]
train: [banana_00, banana_01, banana_02, banana_03, banana_04, banana_05, banana_06, cereal_00, cereal_01, cereal_02, cereal_03,
  cereal_04, cereal_05, cereal_06, milk_00, milk_01, milk_02, milk_03, milk_04, milk_05]
