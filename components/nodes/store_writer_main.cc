// SPDX-License-Identifier: Apache-2.0
// The store_writer executable: the component (components/nodes/store_writer_node.h) in a process of
// its own.
#include "components/nodes/store_writer_node.h"

int main(int argc, char** argv) {
  return nbv::components::RunComponentMain(argc, argv, nbv::components::StoreWriterComponent());
}
