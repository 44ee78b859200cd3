"""The study's report: its tables, text, figures and animation pages, rendered to Markdown and HTML
and written with metrics.json and config.toml (:func:`pinarm.study.write_outputs`)."""
