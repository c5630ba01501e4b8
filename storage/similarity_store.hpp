// Look-alike places as teaching measured them (controller/map/world_map.hpp, Similarity):
// for each place, its most alike other places -- the best score of its grid against theirs
// over 360 deg, its self score, its known cells and the transform between the two grids --
// and whether the place has been compared with every other. Table place_similarity; the view
// place_similarity_by_name shows it by name with each pair's distinctness.
#pragma once

#include <string>
#include <vector>

#include "hal/geometry.hpp"
#include "storage/database.hpp"

namespace magellan::storage {

struct SimilarityRecord {
  std::string place;     // the place whose grid was matched
  std::string other;     // against this place's grid
  int score = 0;         // best lattice score (cells)
  int self_score = 0;    // the place's grid against itself (every cell)
  int known = 0;         // known cells of the place's grid
  hal::Pose2 transform;  // the place's grid frame in other's grid frame at that score

  bool operator==(const SimilarityRecord&) const = default;
};

struct PlaceSimilarity {
  std::string place;
  bool complete = false;  // compared with every other place
  std::vector<SimilarityRecord> similar;  // most alike first

  bool operator==(const PlaceSimilarity&) const = default;
};

class SimilarityStore {
 public:
  explicit SimilarityStore(Database& db) : db_(db) {}  // borrows db

  // Replaces everything stored of `s.place`'s comparisons. Every place named must exist.
  void write(const PlaceSimilarity& s);
  // Every place's comparisons, in place-name order (places with none stored are left out).
  std::vector<PlaceSimilarity> read_all();

 private:
  Database& db_;
};

}  // namespace magellan::storage
