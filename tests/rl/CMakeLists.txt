# rl tests
