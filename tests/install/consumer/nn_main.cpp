// An outside program on hybridnav::nn alone: fits y = 2x - 1 with a one-layer network and Adam,
// then round-trips the network through safetensors. Its link line holds nothing of navigation
// (install_test.cmake checks that).
#include <cmath>
#include <cstdio>

#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/adam.hpp"
#include "hybridnav/nn/network.hpp"
#include "hybridnav/nn/network_io.hpp"
#include "hybridnav/nn/safetensors.hpp"

int main() {
  namespace nn = hybridnav::nn;
  hybridnav::core::Rng rng(7);
  nn::Mlp net(1, nn::mlpLayers({}, 1), rng);
  nn::AdamConfig config;
  config.lr = 0.05;
  nn::Adam adam(net.numParams(), config);
  Eigen::MatrixXf x(1, 16), y(1, 16);
  for (int k = 0; k < 16; ++k) {
    x(0, k) = -1.0f + 2.0f * static_cast<float>(k) / 15.0f;
    y(0, k) = 2.0f * x(0, k) - 1.0f;
  }
  for (int step = 0; step < 2000; ++step) {
    const Eigen::MatrixXf err = net.forward(x) - y;
    net.backward(err * (2.0f / 16.0f));
    adam.step(net);
  }
  nn::SafeTensors st;
  nn::addNetwork(st, "fit", net);
  st.setMetadata("architecture", nn::architectureJson(net));
  const nn::SafeTensors back = nn::SafeTensors::deserialize(st.serialize(), "memory");
  nn::Mlp loaded = nn::networkFromArchitecture(back.requireMetadata("architecture"), "memory");
  nn::readNetwork(back, "fit", loaded);
  Eigen::MatrixXf probe(1, 1);
  probe(0, 0) = 0.5f;
  const float out = loaded.forward(probe)(0, 0);
  std::printf("nn_consumer: f(0.5) = %.4f (want 0)\n", out);
  return std::fabs(out) < 1e-3f ? 0 : 1;
}
