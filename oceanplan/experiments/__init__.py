"""The paper's experiments: Missions 1–3 and the two ablations, as batches of independent mission runs."""
