"""``pinarm.testing``: assertions for a user's own pytest suite about their arm's model."""

__all__: list[str] = []
