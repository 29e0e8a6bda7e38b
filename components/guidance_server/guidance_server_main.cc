// SPDX-License-Identifier: Apache-2.0
#include "components/guidance_server/guidance_server_node.h"

int main(int argc, char** argv) {
  return nbv::components::RunComponentMain(argc, argv, nbv::components::GuidanceServerComponent());
}
