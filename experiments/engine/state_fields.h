// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The field list of a state that travels (accumulator.h): what crosses a thread, a
// process or a file is declared once, as a list its readers and writers walk (the
// model is GTSAM's serialize(Archive&), gtsam/navigation/ImuBias.h).
//
// A state T declares
//
//   template <class V, class... S>
//   static void VisitFields(V& v, S&... states) {
//     v("name", states.member...);   // every member, once, in a fixed order
//   }
//
// and is walked on one state (a writer: S = const T; a reader: S = T) or on several
// in step (Merge: the state and the one merged into it). A visitor takes every kind
// of field a list holds:
//
//   std::int64_t           a count (merges by adding)
//   a leaf                 a value with its own Merge and its own encoding:
//                          RunningMoments, QuantileSketch, ...
//   a state                a type with a field list, walked in turn
//   std::array<F, N>       N fields of one kind
//   std::vector<F>         a state per cell, as many as the study has
//
// The order of the list is the order of the block encoding (block_codec.h); the names
// are the keys of checkpoint.json (checkpoint_file.h). Renaming or reordering a field
// changes both formats: it needs a new format version, as a new field does.

#include <type_traits>

namespace mpcal::experiments {

namespace state_fields_internal {
// Accepts any field: only to ask whether a type has a field list.
struct AnyField {
  template <class... F>
  void operator()(const char*, F&...) {}
};
}  // namespace state_fields_internal

// A type with a field list (above).
template <class T>
concept HasFieldList = requires(state_fields_internal::AnyField& v, T& t) {
  std::remove_const_t<T>::VisitFields(v, t);
};

}  // namespace mpcal::experiments
