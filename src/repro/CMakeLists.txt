# filled in by the repro module
