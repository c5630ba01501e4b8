// Every controller option by its full path (`localization.registration.min_score`), as the
// replay log's header holds them (docs/replay.md): the table of a ControllerOptions, the
// options rebuilt from a table, and one option set from `path=value` text (replay --set).
//
// The table lists the fields of ControllerOptions and its nested options in
// option_table.cpp; a field added to an options struct belongs there too, or a log records
// its default whatever the run used (the state hashes would still show the divergence).
// option_layout() lets a test check that the table leaves no field of ControllerOptions out.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "controller/core/options.hpp"
#include "hal/replay/log_format.hpp"

namespace magellan::host::replay {

std::vector<hal::replay::OptionEntry> option_table(const controller::core::ControllerOptions& options);
// The defaults with every entry of `table` set. Throws std::runtime_error naming an entry
// whose path this program does not know or whose type differs.
controller::core::ControllerOptions options_from(const std::vector<hal::replay::OptionEntry>& table);
// Sets the option `path` to `value` (a number, or true/false for a boolean); throws
// std::runtime_error naming an unknown path or a value that is not of its type.
void set_option(controller::core::ControllerOptions& options, std::string_view assignment);

// Where each field of the table lies in a ControllerOptions: byte offset and size, in table
// order.
struct FieldSpan {
  std::size_t offset = 0;
  std::size_t size = 0;
};
std::vector<FieldSpan> option_layout();

}  // namespace magellan::host::replay
