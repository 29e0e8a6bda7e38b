// SPDX-License-Identifier: Apache-2.0
// The view_executor executable: the component (components/view_executor/view_executor_node.h) in a
// process of its own.
#include "components/view_executor/view_executor_node.h"

int main(int argc, char** argv) {
  return nbv::components::RunComponentMain(argc, argv, nbv::components::ViewExecutorComponent());
}
