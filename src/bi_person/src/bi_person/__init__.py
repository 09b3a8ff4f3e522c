"""The person side: the body capsules built from the keypoints (bi_person.body)."""
