// Private helper of the Deform filters' array-name setters. Not installed, not wrapped.
#ifndef DeformArrayNames_h
#define DeformArrayNames_h

#include <string>

namespace deform
{
/**
 * The array name a setter stores: empty for no array, whether it is given as null, as "" or
 * as "None" (what ParaView's array lists with a none_string send).
 */
inline std::string ArrayNameOrNone(const char* name)
{
  const std::string value = name ? name : "";
  return value == "None" ? std::string() : value;
}
} // namespace deform

#endif
