"""The study's measurements: per-joint step figures and the simple models' predictions (the
paper's claims tested against them are the report's, :mod:`pinarm.study.report.claims`)."""
