#pragma once
// The fusion checkpoint: one JSON document (docs/checkpoint.md) holding the
// format version, provenance, the resolved configs, the feature statistics,
// every layer's shape and weights, and the training summary, followed by a
// checksum of all the bytes before it. Reading validates everything: a
// truncated, edited or inconsistent checkpoint is an InputError, never a model
// that silently predicts something else.
#include <cstdint>
#include <string>
#include <string_view>

#include "predictor/checkpoint_io.hpp"
#include "predictor/fusion_model.hpp"

namespace trajfuse {

// Format 1: the paper variant (method.md exactly). Format 2: the extended
// variant (config.fusion.variant, the leader block, the standstill gate);
// a build that predates it refuses it on the format line (exit 2).
inline constexpr const char* kFusionCheckpointFormat = "trajfuse.fusion-checkpoint/1";
inline constexpr const char* kFusionCheckpointFormatExtended = "trajfuse.fusion-checkpoint/2";
// Format 2 with the follow candidate (a seventh output): a build that knows
// only formats 1 and 2 refuses it on its `format` line.
inline constexpr const char* kFusionCheckpointFormatFollow = "trajfuse.fusion-checkpoint/3";
// Format 2 with the two sharp-turn candidates (and the follow candidate as
// config.fusion.extended.follow.enabled says, before them): a build that
// knows only formats 1 to 3 refuses it on its `format` line.
inline constexpr const char* kFusionCheckpointFormatSharpTurns = "trajfuse.fusion-checkpoint/4";
// Format 2 with the baseline's other modes as candidates (and the follow and
// sharp-turn candidates as their keys say, before them): a build that knows
// only formats 1 to 4 refuses it on its `format` line.
inline constexpr const char* kFusionCheckpointFormatBaselineModes = "trajfuse.fusion-checkpoint/5";

// Provenance of a model trained now: trajfuse version, git commit, build type,
// the hash of the resolved configs, the seed, and `inputs` (caller's record of
// the data, e.g. file hashes and sample counts).
nlohmann::ordered_json fusion_provenance(const PredictorConfig& predictor, const FusionConfig& fusion,
                                         const nlohmann::ordered_json& inputs);

// The resolved configs as stored under "config" (and hashed in provenance).
nlohmann::ordered_json fusion_configs_to_json(const PredictorConfig& predictor, const FusionConfig& fusion);

// Serialised text, deterministic: same model -> same bytes. Ends with '\n'.
std::string checkpoint_to_text(const FusionModel& model);
// `name` (usually the file path) prefixes every error.
FusionModel checkpoint_from_text(const std::string& text, const std::string& name);

void save_checkpoint(const std::string& path, const FusionModel& model);  // atomic
FusionModel load_checkpoint(const std::string& path);

}  // namespace trajfuse
