# The seed paper (Yan & Xu 2015): its Tables 1-4 recomputed with the reading of docs/seed.md.
mfv_verify_module(seed SOURCES src/seed_tables.cpp PUBLIC mfv_verify_references PRIVATE mfv_schemes mfv_fields mfv_particles fmt::fmt)
