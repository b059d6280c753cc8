#pragma once
/// @file
/// A stable counting sort of indices by small integer keys (deterministic, linear time): the
/// transpose of a sparse matrix, the grouping of unknowns into cells.

#include <cstddef>
#include <vector>

namespace caisson::sph {

/// The bucket starts of a counting sort: start[c] = the number of keys below c, for the keys in
/// [0, n_keys) (start has n_keys + 1 entries, the last key.size()).
template <class Key>
void counting_sort_starts(const std::vector<Key>& key, std::size_t n_keys,
                          std::vector<int>& start) {
  start.assign(n_keys + 1, 0);
  for (const Key k : key)
    ++start[static_cast<std::size_t>(k) + 1];
  for (std::size_t c = 0; c < n_keys; ++c)
    start[c + 1] += start[c];
}

/// Stable counting sort of the indices 0 .. key.size() - 1 by their keys in [0, n_keys): the
/// indices with key c are order[start[c] .. start[c + 1]), in increasing order.
template <class Key>
void counting_sort(const std::vector<Key>& key, std::size_t n_keys, std::vector<int>& start,
                   std::vector<int>& order) {
  counting_sort_starts(key, n_keys, start);
  order.resize(key.size());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t q = 0; q < key.size(); ++q)
    order[static_cast<std::size_t>(fill[static_cast<std::size_t>(key[q])]++)] = static_cast<int>(q);
}

} // namespace caisson::sph
