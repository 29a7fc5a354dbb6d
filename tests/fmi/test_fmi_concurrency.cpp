// Parallel masters: several FMU instances instantiated, initialised and stepped at once from
// several threads give the outputs each gives alone. Instantiation reads the scenario and (for
// the bundled scenario) the HDF5 sample, which Debian's serial HDF5 allows one thread at a
// time: the checkpoints library serialises it.
#include "fmi/fmi_support.hpp"

#include <atomic>
#include <thread>

using namespace fmi_test;

namespace {

struct Job {
  std::string name;
  std::string scenario;  // empty: the bundled resources/scenario.yaml (an HDF5 sample)
  std::int32_t seed = 0;
  std::int32_t threads = 1;
};

struct Result {
  std::vector<Outputs> outputs;
  std::size_t state_bytes = 0;
  std::string error;  // empty: every call answered OK
};

// One instance through its whole life: instantiate, parameters, initialise, 12 steps of a
// cooling (2 K each, 1 K per DEM iteration), serialize its state. No Catch2 macros: they are
// not thread-safe; the calling thread checks the result.
Result run_job(Fmu& fmu, const Job& job) {
  Result r;
  try {
    auto in = fmu.instantiate(job.name);
    const auto& md = fmu.model();
    auto need = [&](int status, const char* what) {
      if (status != fmi_master::kOK) throw std::runtime_error(std::string(what) + ": " + in->last_error());
    };
    if (!job.scenario.empty()) need(in->set_string(md.find("scenario")->vr, job.scenario), "scenario");
    need(in->set_integer(md.find("seed")->vr, job.seed), "seed");
    need(in->set_integer(md.find("threads")->vr, job.threads), "threads");
    need(in->set_real(md.find("max_dT_per_iteration")->vr, 1.0), "max_dT_per_iteration");
    need(in->set_string(md.find("relaxation")->vr, "none"), "relaxation");
    need(in->enter_initialization(0.0, 24.0), "enter initialization");
    need(in->exit_initialization(), "exit initialization");
    const std::uint32_t T = md.find("T")->vr;
    const char* reals[] = {"sigma_xx", "sigma_yy", "sigma_zz", "eps_xx",
                           "eps_yy",   "eps_zz",   "damage",   "crack_area_density", "T_sample"};
    const char* ints[] = {"broken_bonds", "bonds", "iterations"};
    double t = 0;
    for (int k = 1; k <= 12; ++k) {
      need(in->set_real(T, 723.15 - 2.0 * k), "T");
      need(in->do_step(t, 2.0), "doStep");
      t += 2.0;
      Outputs o;
      o.t = t;
      for (const char* n : reals) {
        double x = 0;
        need(in->get_real(md.find(n)->vr, x), n);
        o.reals.push_back(x);
      }
      for (const char* n : ints) {
        std::int32_t x = 0;
        need(in->get_integer(md.find(n)->vr, x), n);
        o.ints.push_back(x);
      }
      r.outputs.push_back(o);
    }
    void* s = nullptr;
    std::vector<std::uint8_t> bytes;
    need(in->get_state(&s), "GetFMUstate");
    need(in->serialize_state(s, bytes), "SerializeFMUstate");
    need(in->free_state(&s), "FreeFMUstate");
    r.state_bytes = bytes.size();
    need(in->terminate(), "Terminate");
  } catch (const std::exception& e) {
    r.error = job.name + ": " + e.what();
  }
  return r;
}

void concurrent_instances(const fs::path& file) {
  auto fmu = Fmu::open(file);
  const std::vector<Job> jobs = {{"bundled-1", "", 1, 1},       {"bundled-2", "", 2, 2},
                                 {"bundled-3", "", 3, 1},       {"small-1", kSmallScenario, 1, 1},
                                 {"small-2", kSmallScenario, 2, 2}, {"bundled-1b", "", 1, 2}};
  // Each alone, one after the other.
  std::vector<Result> alone;
  for (const Job& j : jobs) {
    alone.push_back(run_job(*fmu, j));
    INFO(alone.back().error);
    REQUIRE(alone.back().error.empty());
    REQUIRE(alone.back().outputs.size() == 12);
  }
  CHECK(alone[0].outputs == alone[5].outputs);  // the same instance on 1 and 2 threads
  CHECK_FALSE(alone[0].outputs == alone[1].outputs);  // another seed, other inclusions
  // All at once, released together so that their instantiations overlap; three rounds.
  for (int round = 0; round < 3; ++round) {
    std::vector<Result> together(jobs.size());
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    for (std::size_t k = 0; k < jobs.size(); ++k)
      threads.emplace_back([&, k] {
        ready.fetch_add(1);
        while (ready.load() < static_cast<int>(jobs.size())) std::this_thread::yield();
        together[k] = run_job(*fmu, jobs[k]);
      });
    for (auto& t : threads) t.join();
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      INFO("round " << round << ", " << jobs[k].name << " " << together[k].error);
      REQUIRE(together[k].error.empty());
      CHECK(together[k].outputs == alone[k].outputs);
      CHECK(together[k].state_bytes == alone[k].state_bytes);
    }
  }
}

}  // namespace

TEST_CASE("FMI 2 instances instantiated and stepped concurrently give their single-instance outputs",
          "[fmi][threads]") {
  concurrent_instances(kFmu2);
}
TEST_CASE("FMI 3 instances instantiated and stepped concurrently give their single-instance outputs",
          "[fmi][threads]") {
  concurrent_instances(kFmu3);
}
