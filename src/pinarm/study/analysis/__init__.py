"""The study's measurements and verdicts: per-joint step figures, the simple models' predictions
and the paper's claims tested."""
