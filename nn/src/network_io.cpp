// Networks to and from safetensors: architecture JSON and named parameter tensors.
#include "hybridnav/nn/network_io.hpp"

#include <cmath>
#include <initializer_list>
#include <span>

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/json.hpp"

namespace hybridnav::nn {

using core::InputError;

namespace {

const char* activationName(Activation a) {
  switch (a) {
    case Activation::Identity:
      return "Identity";
    case Activation::Relu:
      return "ReLU";
    case Activation::LeakyRelu:
      return "LeakyReLU";
    case Activation::Tanh:
      return "Tanh";
  }
  return "Identity";
}

std::string layerJson(const Layer& layer) {
  return std::visit(
      [](const auto& l) -> std::string {
        using T = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<T, Linear>) {
          return R"({"type":"Linear","out_features":)" + std::to_string(l.out_features) + "}";
        } else if constexpr (std::is_same_v<T, Relu>) {
          return R"({"type":"ReLU"})";
        } else if constexpr (std::is_same_v<T, LeakyRelu>) {
          return R"({"type":"LeakyReLU","negative_slope":)" + jsonNumber(l.negative_slope) + "}";
        } else if constexpr (std::is_same_v<T, Tanh>) {
          return R"({"type":"Tanh"})";
        } else {
          return R"({"type":"Conv1d","in_channels":)" + std::to_string(l.in_channels) +
                 ",\"out_channels\":" + std::to_string(l.out_channels) +
                 ",\"kernel_size\":" + std::to_string(l.kernel) +
                 ",\"stride\":" + std::to_string(l.stride) +
                 ",\"passthrough\":" + std::to_string(l.passthrough) + ",\"activation\":\"" +
                 activationName(l.activation) +
                 "\",\"negative_slope\":" + jsonNumber(l.negative_slope) + "}";
        }
      },
      layer);
}

/// Reads the members of a JSON object, refusing any not in `allowed`.
class Fields {
 public:
  Fields(const JsonValue& v, std::string where, std::initializer_list<const char*> allowed)
      : v_(v), where_(std::move(where)) {
    if (!v.isObject()) throw InputError(where_ + " must be an object, got " + v.dump());
    for (const auto& [key, value] : v.asObject()) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || key == a;
      if (!ok) throw InputError(where_ + ": unknown field " + core::quote(key));
    }
  }
  const JsonValue& get(const char* key) const {
    const JsonValue* f = v_.find(key);
    if (!f) throw InputError(where_ + ": missing field '" + key + "'");
    return *f;
  }
  int integer(const char* key) const {
    const JsonValue& f = get(key);
    const auto i = f.isNumber() ? f.integer() : std::nullopt;
    if (!i || *i < 0 || *i > 1'000'000'000)
      throw InputError(where_ + ": field '" + key + "' must be a non-negative integer, got " +
                       f.dump());
    return static_cast<int>(*i);
  }
  float number(const char* key) const {
    const JsonValue& f = get(key);
    if (!f.isNumber())
      throw InputError(where_ + ": field '" + key + "' must be a number, got " + f.dump());
    return static_cast<float>(f.asDouble());
  }
  std::string string(const char* key) const {
    const JsonValue& f = get(key);
    if (!f.isString())
      throw InputError(where_ + ": field '" + key + "' must be a string, got " + f.dump());
    return f.asString();
  }

 private:
  const JsonValue& v_;
  std::string where_;
};

Activation parseActivation(const std::string& name, const std::string& where) {
  for (Activation a :
       {Activation::Identity, Activation::Relu, Activation::LeakyRelu, Activation::Tanh})
    if (name == activationName(a)) return a;
  throw InputError(where + ": unknown activation " + core::quote(name) +
                   " (valid: Identity, ReLU, LeakyReLU, Tanh)");
}

Layer parseLayer(const JsonValue& v, const std::string& where) {
  const JsonValue* type = v.find("type");
  if (!type || !type->isString()) throw InputError(where + " needs a string field 'type'");
  const std::string& t = type->asString();
  if (t == "Linear") {
    const Fields f(v, where, {"type", "out_features"});
    return Linear{f.integer("out_features")};
  }
  if (t == "ReLU") {
    const Fields f(v, where, {"type"});
    return Relu{};
  }
  if (t == "LeakyReLU") {
    const Fields f(v, where, {"type", "negative_slope"});
    return LeakyRelu{f.number("negative_slope")};
  }
  if (t == "Tanh") {
    const Fields f(v, where, {"type"});
    return Tanh{};
  }
  if (t == "Conv1d") {
    const Fields f(v, where,
                   {"type", "in_channels", "out_channels", "kernel_size", "stride", "passthrough",
                    "activation", "negative_slope"});
    Conv1d c;
    c.in_channels = f.integer("in_channels");
    c.out_channels = f.integer("out_channels");
    c.kernel = f.integer("kernel_size");
    c.stride = f.integer("stride");
    c.passthrough = f.integer("passthrough");
    c.activation = parseActivation(f.string("activation"), where);
    c.negative_slope = f.number("negative_slope");
    return c;
  }
  throw InputError(where + ": unknown layer type '" + t +
                   "' (valid: Linear, ReLU, LeakyReLU, Tanh, Conv1d)");
}

std::string tensorName(const std::string& prefix, const std::string& name) {
  return prefix + "." + name;
}

std::vector<std::int64_t> shape64(const std::vector<int>& shape) {
  return {shape.begin(), shape.end()};
}

}  // namespace

std::string architectureJson(const Mlp& net) {
  std::string out = "{\"input_dim\":" + std::to_string(net.inputDim()) + ",\"layers\":[";
  for (std::size_t i = 0; i < net.layers().size(); ++i) {
    if (i) out += ',';
    out += layerJson(net.layers()[i]);
  }
  return out + "]}";
}

Mlp networkFromArchitecture(const std::string& json, const std::string& context) {
  const JsonValue v = JsonValue::parse(json, context);
  const Fields f(v, context, {"input_dim", "layers"});
  const int input_dim = f.integer("input_dim");
  const JsonValue& layers = f.get("layers");
  if (!layers.isArray() || layers.asArray().empty())
    throw InputError(context + ": 'layers' must be a non-empty array");
  std::vector<Layer> list;
  for (std::size_t i = 0; i < layers.asArray().size(); ++i)
    list.push_back(parseLayer(layers.asArray()[i], context + " layer " + std::to_string(i)));
  try {
    return Mlp(input_dim, std::move(list));
  } catch (const InputError& e) {
    throw InputError(context + ": " + e.what());
  }
}

void addNetwork(SafeTensors& st, const std::string& prefix, const Mlp& net) {
  for (const auto& t : net.tensors())
    st.add<float>(
        tensorName(prefix, t.name), shape64(t.shape),
        std::span<const float>(net.params().data() + t.offset, static_cast<std::size_t>(t.size())));
}

void readNetwork(const SafeTensors& st, const std::string& prefix, Mlp& net) {
  for (const auto& t : net.tensors()) {
    const std::string name = tensorName(prefix, t.name);
    const TensorData* data = st.find(name);
    const std::string where = st.source().empty() ? std::string("safetensors") : st.source();
    if (!data)
      throw InputError(where + ": missing tensor '" + name + "' (the architecture needs shape " +
                       shapeText(shape64(t.shape)) + ")");
    if (data->shape != shape64(t.shape))
      throw InputError(where + ": tensor '" + name + "' has shape " + shapeText(data->shape) +
                       ", the architecture needs " + shapeText(shape64(t.shape)));
    const std::vector<float> values = st.read<float>(name, data->shape);
    for (float x : values)
      if (!std::isfinite(x))
        throw InputError(where + ": tensor '" + name + "' holds a non-finite value");
    net.params().segment(t.offset, t.size()) =
        Eigen::Map<const Eigen::VectorXf>(values.data(), t.size());
  }
}

bool isNetworkTensor(const std::string& name, const std::string& prefix) {
  return name.size() > prefix.size() + 1 && name.compare(0, prefix.size(), prefix) == 0 &&
         name[prefix.size()] == '.';
}

}  // namespace hybridnav::nn
