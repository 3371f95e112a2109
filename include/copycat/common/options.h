// Options structs loaded from and saved to YAML through one field list.
//
// An options struct declares its fields once:
//
//   struct FooOptions {
//     int width = 300;
//     Protocol protocol = Protocol::kPaper;
//     template <typename Self, typename Visitor>
//     static void Fields(Self& self, Visitor& v) {
//       v("width", self.width);
//       v("protocol", self.protocol);
//     }
//     void Validate() const;  // throws InvalidArgument naming the bad field
//   };
//
// LoadOptions<FooOptions>(node, "what") reads it (missing keys keep their in-class
// defaults; unknown keys and wrong types are errors that name the key), SaveOptions writes
// the resolved options back. Enums need an EnumNames<E> specialisation.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "copycat/common/check.h"

namespace copycat {

// Specialise with: static constexpr std::pair<E, const char*> kValues[] = {...};
template <typename E>
struct EnumNames;

template <typename E>
std::string EnumToString(E value) {
  for (const auto& [v, name] : EnumNames<E>::kValues) {
    if (v == value) return name;
  }
  return "?";
}

template <typename E>
std::string EnumChoices() {
  std::string out;
  for (const auto& [v, name] : EnumNames<E>::kValues) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

template <typename E>
E EnumFromString(const std::string& text, const std::string& what) {
  for (const auto& [v, name] : EnumNames<E>::kValues) {
    if (text == name) return v;
  }
  throw InvalidArgument(StrCat(what, ": unknown value '", text, "'; expected one of: ", EnumChoices<E>()));
}

namespace internal {
template <typename T, typename = void>
struct HasFields : std::false_type {};
struct NullVisitor {
  template <typename U>
  void operator()(const char*, U&) {}
};
template <typename T>
struct HasFields<T, std::void_t<decltype(T::Fields(std::declval<T&>(), std::declval<NullVisitor&>()))>>
    : std::true_type {};
template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};
}  // namespace internal

// Reads fields from a YAML map and remembers which keys were asked for.
class OptionsReader {
 public:
  OptionsReader(YAML::Node node, std::string context) : node_(std::move(node)), context_(std::move(context)) {
    COPYCAT_CHECK_ARG(!node_ || node_.IsNull() || node_.IsMap(), context_,
                      ": expected a map of options, got ", Describe(node_));
  }

  template <typename T>
  void operator()(const char* key, T& value) {
    known_.insert(key);
    if (!node_ || node_.IsNull()) return;
    const YAML::Node child = node_[key];
    if (!child.IsDefined() || child.IsNull()) return;
    Convert(child, StrCat(context_, ".", key), value);
  }

  // Throws if the map holds a key no field asked for.
  void Finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (known_.count(key) == 0) {
        std::string choices;
        for (const auto& k : known_) choices += (choices.empty() ? "" : ", ") + k;
        throw InvalidArgument(StrCat(context_, ": unknown key '", key, "'; expected one of: ", choices));
      }
    }
  }

 private:
  static std::string Describe(const YAML::Node& n) {
    if (!n) return "nothing";
    switch (n.Type()) {
      case YAML::NodeType::Scalar:
        return StrCat("the scalar '", n.Scalar(), "'");
      case YAML::NodeType::Sequence:
        return "a sequence";
      case YAML::NodeType::Map:
        return "a map";
      default:
        return "null";
    }
  }

  template <typename T>
  static void Convert(const YAML::Node& n, const std::string& what, T& value) {
    if constexpr (internal::HasFields<T>::value) {
      OptionsReader child(n, what);
      T::Fields(value, child);
      child.Finish();
    } else if constexpr (std::is_enum_v<T>) {
      COPYCAT_CHECK_ARG(n.IsScalar(), what, ": expected one of ", EnumChoices<T>(), ", got ", Describe(n));
      value = EnumFromString<T>(n.Scalar(), what);
    } else if constexpr (internal::IsVector<T>::value) {
      COPYCAT_CHECK_ARG(n.IsSequence(), what, ": expected a sequence, got ", Describe(n));
      T out;
      for (std::size_t i = 0; i < n.size(); ++i) {
        typename T::value_type item{};
        Convert(n[i], StrCat(what, "[", i, "]"), item);
        out.push_back(std::move(item));
      }
      value = std::move(out);
    } else {
      COPYCAT_CHECK_ARG(n.IsScalar(), what, ": expected a ", TypeName<T>(), ", got ", Describe(n));
      try {
        value = n.as<T>();
      } catch (const YAML::Exception&) {
        throw InvalidArgument(StrCat(what, ": expected a ", TypeName<T>(), ", got '", n.Scalar(), "'"));
      }
    }
  }

  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, bool>) return "boolean (true/false)";
    if constexpr (std::is_integral_v<T>) return "integer";
    if constexpr (std::is_floating_point_v<T>) return "number";
    return "string";
  }

  YAML::Node node_;
  std::string context_;
  std::set<std::string> known_;
};

// Writes fields into a YAML map.
class OptionsWriter {
 public:
  template <typename T>
  void operator()(const char* key, const T& value) {
    node_[key] = ToNode(value);
  }
  const YAML::Node& node() const { return node_; }

  template <typename T>
  static YAML::Node ToNode(const T& value) {
    if constexpr (internal::HasFields<T>::value) {
      OptionsWriter child;
      T::Fields(value, child);
      return child.node_;
    } else if constexpr (std::is_enum_v<T>) {
      return YAML::Node(EnumToString(value));
    } else if constexpr (internal::IsVector<T>::value) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (const auto& item : value) seq.push_back(ToNode(item));
      return seq;
    } else {
      return YAML::Node(value);
    }
  }

 private:
  YAML::Node node_{YAML::NodeType::Map};
};

// Loads options of type T from a YAML map; `context` names it in error messages.
template <typename T>
T LoadOptions(const YAML::Node& node, const std::string& context) {
  T options;
  OptionsReader reader(node, context);
  T::Fields(options, reader);
  reader.Finish();
  options.Validate();
  return options;
}

// Loads options of type T from a YAML file. With `section`, reads that top-level key and
// rejects any other top-level key.
template <typename T>
T LoadOptionsFile(const std::string& path, const std::string& section = "") {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InvalidArgument(StrCat("config file '", path, "': cannot be opened (", std::strerror(errno), ")"));
  } catch (const YAML::Exception& e) {
    throw InvalidArgument(StrCat("config file '", path, "': malformed YAML: ", e.what()));
  }
  if (section.empty()) return LoadOptions<T>(root, path);
  COPYCAT_CHECK_ARG(root.IsMap(), "config file '", path, "': expected a map with key '", section, "'");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    COPYCAT_CHECK_ARG(key == section, "config file '", path, "': unknown top-level key '", key,
                      "'; expected '", section, "'");
  }
  return LoadOptions<T>(root[section], StrCat(path, ": ", section));
}

template <typename T>
YAML::Node SaveOptions(const T& options) {
  return OptionsWriter::ToNode(options);
}

template <typename T>
std::string OptionsToYamlString(const T& options) {
  YAML::Emitter out;
  out << SaveOptions(options);
  return out.c_str();
}

}  // namespace copycat
