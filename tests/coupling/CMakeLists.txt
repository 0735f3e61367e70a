gouge_add_test(NAME coupling_fast_tests LABELS fast SOURCES fast_band_width.cpp LIBS gouge_coupling)
