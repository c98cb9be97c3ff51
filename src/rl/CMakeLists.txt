# rl: MLP, back-propagation, TD value iteration, Q-learning. Knows no soccer.
