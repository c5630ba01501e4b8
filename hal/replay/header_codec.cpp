#include "hal/replay/header_codec.hpp"

#include "hal/rng.hpp"

namespace magellan::hal::replay {

namespace {

void encode_options(ByteWriter& w, const std::vector<OptionEntry>& options) {
  w.u32(static_cast<std::uint32_t>(options.size()));
  for (const OptionEntry& e : options) {
    w.str(e.path);
    w.u8(static_cast<std::uint8_t>(e.type));
    w.u64(e.value);
  }
}

// An option table of a real controller has about 150 entries; more is a damaged count.
constexpr std::uint32_t kMaxOptions = 4096;

}  // namespace

void encode(ByteWriter& w, const LogHeader& h) {
  w.u8(static_cast<std::uint8_t>(RecordKind::kHeader));
  w.str(h.program_version);
  w.str(h.command);
  w.str(h.world);
  w.u64(h.world_hash);
  w.u64(h.seed);
  w.u64(h.options_hash);
  w.u64(h.map_hash);
  w.str(h.map_database);
  encode_options(w, h.options);
}

LogHeader decode_header(ByteReader& r) {
  LogHeader h;
  h.program_version = r.str("program version");
  h.command = r.str("command");
  h.world = r.str("world");
  h.world_hash = r.u64("world hash");
  h.seed = r.u64("seed");
  h.options_hash = r.u64("options hash");
  h.map_hash = r.u64("map hash");
  h.map_database = r.str("map database");
  const std::uint32_t n = r.u32("option count");
  if (n > kMaxOptions) r.fail("option count", "is " + std::to_string(n) + ", more than " + std::to_string(kMaxOptions));
  h.options.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    OptionEntry e;
    e.path = r.str("option path");
    const std::uint8_t type = r.u8("option type");
    if (type > static_cast<std::uint8_t>(OptionType::kBoolean))
      r.fail("option type", "of '" + e.path + "' is " + std::to_string(type) + ", not 0, 1 or 2");
    e.type = static_cast<OptionType>(type);
    e.value = r.u64("option value");
    if (e.type == OptionType::kBoolean && e.value > 1)
      r.fail("option value", "of '" + e.path + "' is " + std::to_string(e.value) + ", not a boolean");
    h.options.push_back(std::move(e));
  }
  if (!r.done()) r.fail("header", "has " + std::to_string(r.rest().size()) + " bytes after its last field");
  if (options_hash(h.options) != h.options_hash)
    r.fail("options hash", "does not match the option table it heads");
  return h;
}

std::uint64_t options_hash(const std::vector<OptionEntry>& options) {
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  encode_options(w, options);
  Fnv1a h;
  h.add_bytes(bytes.data(), bytes.size());
  return h.value();
}

}  // namespace magellan::hal::replay
