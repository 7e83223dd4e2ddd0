// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A flag whose value is one of a few names, held as its enum (no flag value is
// compared as text): CLI11's CheckedTransformer maps each name to the enum, and an
// IsMember in front of it refuses any other text (the enum's integer too) as
// "--flag: x not in {a,b}", a parse error (exit 2). --help shows ENUM:{a,b}.

#include <CLI/CLI.hpp>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace mpcal::experiments {

template <class E>
using FlagChoices = std::vector<std::pair<std::string, E>>;

// The choices of `values` by the names a function of theirs gives (LogUnitName, ...).
template <class E, class Name>
FlagChoices<E> NamedChoices(std::initializer_list<E> values, Name name) {
  FlagChoices<E> choices;
  for (const E value : values) choices.emplace_back(std::string(name(value)), value);
  return choices;
}

// Adds the choices to `option` (bound to an E or a std::optional<E>).
template <class E>
CLI::Option* WithChoices(CLI::Option* option, const FlagChoices<E>& choices) {
  std::vector<std::string> names;
  for (const auto& choice : choices) names.push_back(choice.first);
  // transform() puts each validator first: IsMember runs before the transformer.
  return option->transform(CLI::CheckedTransformer(choices).description(""))
      ->transform(CLI::IsMember(names));
}

}  // namespace mpcal::experiments
