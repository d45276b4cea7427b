"""Concept studies (seeds 000-003): parameter adaption, in-wheel vs on-board, battery placement, EV conversion."""
