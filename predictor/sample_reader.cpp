#include "predictor/sample_reader.hpp"

#include "predictor/errors.hpp"

namespace trajfuse {

SampleReader::SampleReader(const std::string& path) : reader_(path) {}

bool SampleReader::next(Sample& sample) {
  nlohmann::json j;
  while (reader_.next(j)) {
    try {
      if (decoder_.consume(j)) continue;
      sample = sample_from_json(j);
      return true;
    } catch (const InputError& e) {
      throw InputError(reader_.where() + ": " + e.what());
    }
  }
  return false;
}

}  // namespace trajfuse
