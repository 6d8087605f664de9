#pragma once
// Predictions of any outside predictor, read from a JSONL file keyed by sample id.
#include <string>
#include <unordered_map>

#include "predictor/predictor.hpp"

namespace trajfuse {

class FilePredictor final : public Predictor {
 public:
  // Loads and validates the whole file; duplicate ids are an InputError that
  // lists the first few.
  explicit FilePredictor(const std::string& path);
  std::string name() const override { return "file"; }
  // Ids missing from the file are an InputError listing the first few.
  void predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) override;
  std::size_t size() const { return by_id_.size(); }

 private:
  std::string path_;
  std::unordered_map<std::string, Prediction> by_id_;
};

// "a, b, c and 7 more": ids for one-line error messages.
std::string list_first_ids(const std::vector<std::string>& ids, std::size_t shown = 5);

}  // namespace trajfuse
