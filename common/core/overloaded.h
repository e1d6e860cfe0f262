#pragma once

namespace usar {

/// A visitor made of lambdas, one per alternative, for std::visit:
/// `std::visit(Overloaded{[](const A&) {...}, [](const B&) {...}}, v)`.
template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace usar
