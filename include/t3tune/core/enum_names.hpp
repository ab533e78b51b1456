// One {value, "name"} table per enum gives its printing, its parsing and the "one of a, b, c" text:
//
//   inline constexpr EnumName<Integrator> kIntegratorNames[] = {{Integrator::kRk4, "rk4"}, {Integrator::kCvode, "cvode"}};
//   T3TUNE_ENUM_FUNCTIONS(Integrator, kIntegratorNames)   // IntegratorToString, StringToIntegrator, IntegratorNames
//
// IntegratorNames() is "rk4, cvode" (for messages such as "'x' is not one of rk4, cvode").
#pragma once

#include <cstddef>
#include <string>

namespace t3tune {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename E, std::size_t N>
const char* NameOf(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

template <typename E, std::size_t N>
bool ValueOf(const EnumName<E> (&table)[N], const std::string& name, E* value) {
  for (const EnumName<E>& entry : table) {
    if (name == entry.name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

template <typename E, std::size_t N>
std::string NamesOf(const EnumName<E> (&table)[N]) {
  std::string s;
  for (const EnumName<E>& entry : table) s += (s.empty() ? "" : ", ") + std::string(entry.name);
  return s;
}

}  // namespace t3tune

// The three functions of an enum E from its table.
#define T3TUNE_ENUM_FUNCTIONS(E, table)                                                                    \
  inline const char* E##ToString(E value) { return ::t3tune::NameOf(table, value); }                    \
  inline bool StringTo##E(const std::string& name, E* value) { return ::t3tune::ValueOf(table, name, value); } \
  inline std::string E##Names() { return ::t3tune::NamesOf(table); }
