# podia::io — output files over POSIX with every call checked: files that appear whole or not
# at all, the append-only checkpoint, the one-writer folder lock, and temporaries that are
# removed on failure, on SIGINT/SIGTERM, and (after kill -9) by the next run.
add_library(podia_io io.cpp)
add_library(podia::io ALIAS podia_io)
target_include_directories(podia_io PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(podia_io PUBLIC cxx_std_20)
target_link_libraries(podia_io PRIVATE podia_warnings)

# podia::tables — results.csv and cells.csv: their columns come from the sweep (config/) and
# the measures' field list (analysis/); written and read back strictly (a resumed checkpoint).
add_library(podia_tables results_io.cpp)
add_library(podia::tables ALIAS podia_tables)
target_include_directories(podia_tables PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_tables PUBLIC podia::config podia::analysis PRIVATE podia_warnings)
