# The Bayesian Intention posterior over which object the person is reaching for.
# header.stamp is the stamp of the keypoints message it was computed from;
# header.frame_id the frame the features were computed in (the robot base frame).
Header header
string model                   # name of the model that produced it, e.g. "bayesian_intention"
IntentHypothesis[] hypotheses  # one per scene object, probabilities sum to 1
string predicted_target        # argmax of hypotheses
float64 predicted_probability  # its probability, [0, 1]
float64 entropy                # of the posterior, bits; 0 = certain, log2(n) = uniform
ModalityEvidence[] evidence    # per modality, what this frame's evidence was
