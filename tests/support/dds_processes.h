// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/child_process.h"

namespace nbv::testing {

// Environment for one test case's DDS processes: the loopback configuration, a domain of its own
// (from the test's name) and a discovery tag of its own, so parallel runs never see each other.
void IsolateDds(const std::string& test_name);

// Starts build/bin/<component> with `--set` for each of `sets`.
std::unique_ptr<ChildProcess> StartComponent(const std::string& component,
                                             const std::vector<std::string>& sets = {});

// Waits for a process to exit by polling, killing it after the deadline; returns its exit code,
// -999 when it had to be killed.
int WaitOrKill(ChildProcess* process, std::chrono::seconds deadline);

}  // namespace nbv::testing
