# Sample and track formats: tracks CSV, windows (tracks -> samples), the CSV
# and nuScenes importers. No libsumo, no scoring.
trajfuse_library(trajfuse_formats PUBLIC trajfuse_common trajfuse_predictor)

# The nuScenes devkit's scene lists (data/nuscenes_splits/*.txt) compiled in at
# build time: a changed list regenerates the source, and the binary needs no
# data file at run time (docs/datasets.md, "Splits").
set(TRAJFUSE_SPLIT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data/nuscenes_splits)
set(TRAJFUSE_SPLIT_LISTS train val mini_train mini_val)
set(TRAJFUSE_SPLIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/nuscenes_split_data.cpp)
list(TRANSFORM TRAJFUSE_SPLIT_LISTS PREPEND ${TRAJFUSE_SPLIT_DIR}/ OUTPUT_VARIABLE TRAJFUSE_SPLIT_FILES)
list(TRANSFORM TRAJFUSE_SPLIT_FILES APPEND .txt)
list(JOIN TRAJFUSE_SPLIT_LISTS "," TRAJFUSE_SPLIT_ARG)
add_custom_command(OUTPUT ${TRAJFUSE_SPLIT_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${TRAJFUSE_SPLIT_DIR} -DLISTS=${TRAJFUSE_SPLIT_ARG} -DOUT=${TRAJFUSE_SPLIT_CPP}
    -P ${TRAJFUSE_SPLIT_DIR}/embed_splits.cmake
  DEPENDS ${TRAJFUSE_SPLIT_FILES} ${TRAJFUSE_SPLIT_DIR}/embed_splits.cmake
  COMMENT "Embedding the nuScenes scene lists" VERBATIM)
target_sources(trajfuse_formats PRIVATE ${TRAJFUSE_SPLIT_CPP})
