#include "storage/database_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

namespace magellan::storage {

namespace {

std::uint32_t be32(const unsigned char* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

}  // namespace

DatabaseFile inspect_database_file(const std::string& path) {
  namespace fs = std::filesystem;
  DatabaseFile f;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || st.type() == fs::file_type::not_found) {
    f.kind = ec && st.type() != fs::file_type::not_found ? DatabaseFile::Kind::kUnreadable
                                                         : DatabaseFile::Kind::kMissing;
    f.problem = f.kind == DatabaseFile::Kind::kMissing ? "no such file"
                                                        : "cannot be inspected: " + ec.message();
    return f;
  }
  if (st.type() != fs::file_type::regular) {
    f.kind = DatabaseFile::Kind::kNotRegular;
    f.problem = "is not a regular file";
    return f;
  }
  f.size_bytes = fs::file_size(path, ec);
  f.has_wal = fs::exists(path + "-wal", ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) {
    f.kind = DatabaseFile::Kind::kUnreadable;
    f.problem = "cannot be read (check the permissions)";
    return f;
  }
  if (f.size_bytes == 0) {
    f.kind = DatabaseFile::Kind::kEmpty;
    f.problem = "is an empty file (no magellan schema)";
    return f;
  }
  unsigned char h[100] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const auto got = static_cast<std::size_t>(in.gcount());
  static const char kMagic[] = "SQLite format 3";  // 15 characters and the terminating NUL
  if (got < sizeof h || std::memcmp(h, kMagic, 16) != 0) {
    f.kind = DatabaseFile::Kind::kNotSqlite;
    f.problem = got < sizeof h ? "is not an SQLite database (only " + std::to_string(got) +
                                     " bytes, shorter than the 100-byte header)"
                               : "is not an SQLite database (the header does not start with "
                                 "'SQLite format 3'; the file is something else or its first "
                                 "bytes were overwritten)";
    return f;
  }
  const std::uint32_t raw_page = (static_cast<std::uint32_t>(h[16]) << 8) | h[17];
  f.page_size = raw_page == 1 ? 65536u : raw_page;
  f.user_version = be32(h + 60);
  f.application_id = be32(h + 68);
  if (f.page_size < 512 || f.page_size > 65536 || (f.page_size & (f.page_size - 1)) != 0) {
    f.kind = DatabaseFile::Kind::kNotSqlite;
    f.problem = "is not a valid SQLite database (page size " + std::to_string(f.page_size) +
                " in the header is not a power of two from 512 to 65536)";
    return f;
  }
  // The in-header page count is valid when the "version-valid-for" number matches the change
  // counter (SQLite file format, section 1.3.7).
  if (be32(h + 92) == be32(h + 24)) f.page_count = be32(h + 28);
  const std::uint64_t expected = static_cast<std::uint64_t>(f.page_count) * f.page_size;
  // With a -wal file the main file may legitimately lag behind the header's count.
  if (!f.has_wal && f.page_count > 0 && f.size_bytes < expected) {
    f.kind = DatabaseFile::Kind::kTruncated;
    f.problem = "is truncated: its header says " + std::to_string(f.page_count) + " pages of " +
                std::to_string(f.page_size) + " bytes (" + std::to_string(expected) +
                " bytes) but the file has " + std::to_string(f.size_bytes) + " bytes";
    return f;
  }
  f.kind = DatabaseFile::Kind::kSqlite;
  return f;
}

}  // namespace magellan::storage
