"""Named experiments of the book, each computed once: the named cases
(:mod:`.cases`, one module per chapter's concept), the one physics cache (:mod:`.cache`) and the cache directory
(:mod:`.paths`), parameter sweeps with their SQLite store (:mod:`.sweep`),
openwind runs (:mod:`.openwind`) and time signals read alike for openwind and
the map (:mod:`.time_signals`)."""
