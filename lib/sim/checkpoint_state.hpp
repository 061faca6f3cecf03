#pragma once
/// \file What the stage runner keeps in a checkpoint beside the engine (io::CheckpointExtras):
/// the coupling's state and a consolidation's record so far, stored under fixed names and read
/// back exactly (doubles as they are). Reading names the file and the item that is missing or
/// malformed.

#include "io/checkpoint_file.hpp"
#include "sim/coupled_flow.hpp"
#include "sim/oedometer.hpp"

#include <string>

namespace p2f::sim {

/// Typed access to a checkpoint's extras; InputError `<file>: /extras/<group>/<name> (...)`
/// when an item is missing or has the wrong length.
class ExtrasReader {
 public:
  ExtrasReader(const io::CheckpointExtras& extras, std::string file);
  const std::vector<double>& reals(const std::string& name) const;
  /// `name` with exactly `size` values.
  const std::vector<double>& reals(const std::string& name, std::size_t size) const;
  Real real(const std::string& name) const { return reals(name, 1)[0]; }
  const std::vector<std::int64_t>& integers(const std::string& name) const;
  /// `name` with exactly `size` values.
  const std::vector<std::int64_t>& integers(const std::string& name, std::size_t size) const;
  std::int64_t integer(const std::string& name) const;
  const std::string& string(const std::string& name) const;
  const std::string& file() const { return file_; }

 private:
  const io::CheckpointExtras& extras_;
  std::string file_;
};

/// Stores `state` under the names `coupling.*`.
void put_coupled_flow_state(const CoupledFlowState& state, io::CheckpointExtras& extras);
CoupledFlowState get_coupled_flow_state(const ExtrasReader& in);

/// Stores `record` (the records so far and where the consolidation started) under
/// `consolidation.*`.
void put_consolidation_record(const ConsolidationRecord& record, io::CheckpointExtras& extras);
ConsolidationRecord get_consolidation_record(const ExtrasReader& in);

}  // namespace p2f::sim
