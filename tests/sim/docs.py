"""Level documents in our JSON format (docs/level-format.md) for the tests."""


def level_doc(**fields) -> dict:
    """A level document: a 21 x 12 world with its ground at 1, the sling at (3, 1), one red bird;
    ``fields`` set or replace top-level keys."""
    return {
        "format": "arena-birds-level",
        "version": 1,
        "name": "test",
        "world": {"width": 21, "height": 12, "ground": 1},
        "sling": {"x": 3, "y": 1},
        "birds": ["red"],
        "stars": [1],
        **fields,
    }
