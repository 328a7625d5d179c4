"""The Angry Birds uses of arena: the level solver and the levels' checks, AngryBER's
training, and one decision explained."""
