"""The study's report: the paper's claims with our verdicts, its tables, text, figures and animation pages, rendered to Markdown and HTML
and written with metrics.json and config.toml (:func:`pinarm.study.write_outputs`)."""
