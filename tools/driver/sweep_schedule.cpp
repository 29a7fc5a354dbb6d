#include "driver/sweep_schedule.hpp"

#include "driver/exit_codes.hpp"
#include "driver/sweep_tables.hpp"

#include <chrono>
#include <cstdlib>
#include <sys/wait.h>
#include <thread>

namespace thermodem {

using nlohmann::json;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_sweep_signal = 0;

void LocalRuns::start(std::size_t index, const std::string& id, bool fresh) {
  try {
    running_.push_back(start_run(settings_, index, id, fresh));
  } catch (const std::exception& e) {
    FinishedRun f;
    f.record.id = id;
    f.record.status = "failed";
    f.record.exit_code = 127;
    f.record.message = e.what();
    f.record.host = host_name();
    f.record.rank = settings_.rank;
    f.record.threads = settings_.threads;
    f.record.finished_utc = utc_now();
    failed_to_start_.push_back({index, std::move(f)});
  }
}

std::vector<std::pair<std::size_t, FinishedRun>> LocalRuns::reap() {
  std::vector<std::pair<std::size_t, FinishedRun>> out = std::move(failed_to_start_);
  failed_to_start_.clear();
  for (std::size_t k = 0; k < running_.size();) {
    int status = 0;
    if (::waitpid(running_[k].pid, &status, WNOHANG) != running_[k].pid) {
      ++k;
      continue;
    }
    const RunProcess p = running_[k];
    running_.erase(running_.begin() + static_cast<long>(k));
    if (std::optional<FinishedRun> f = finish_run(settings_, p, status)) out.push_back({p.index, std::move(*f)});
    else start(p.index, p.id, /*fresh=*/true);
  }
  return out;
}

void LocalRuns::stop_all() {
  for (const RunProcess& p : running_) ::kill(p.pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  for (const RunProcess& p : running_) {
    int status = 0;
    while (::waitpid(p.pid, &status, WNOHANG) == 0) {
      if (Clock::now() > deadline) {
        ::kill(p.pid, SIGKILL);
        ::waitpid(p.pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  running_.clear();
}

void SweepLedger::set(std::size_t index, const FinishedRun& f) {
  records[index] = f.record;
  summaries[index] = nullptr;
  if (f.record.status == "done") {
    try {
      summaries[index] = ordered_json::parse(f.summary_text);
    } catch (const json::exception& e) {
      records[index].status = "failed";
      records[index].message = std::string("summary.json does not parse: ") + e.what();
    }
  }
}

void SweepLedger::write_tables() const { write_sweep_tables(sweep, records, summaries, dir); }

namespace {

// The messages of an `assign` and of a `result`.
std::string assign_message(std::size_t index, const std::string& id) {
  return json{{"index", index}, {"id", id}}.dump();
}
std::string result_message(std::size_t index, const FinishedRun& f) {
  return json{{"index", index}, {"record", to_json(f.record)}, {"summary", f.summary_text}}.dump();
}

}  // namespace

bool coordinate(SweepLedger& ledger, std::deque<std::size_t> todo, LocalRuns& local, SweepComm& comm,
                SweepProgress& progress) {
  std::deque<int> free_remote;  // one entry per free slot of another rank
  std::size_t remote_running = 0;
  auto record = [&](std::size_t index, const FinishedRun& f) {
    ledger.set(index, f);
    ledger.write_tables();
    progress.finished(ledger.records[index], local.running() + remote_running);
  };
  while (g_sweep_signal == 0) {
    bool busy = false;
    while (!todo.empty() && local.free_slot()) {
      local.start(todo.front(), ledger.sweep.runs[todo.front()].id);
      todo.pop_front();
      busy = true;
    }
    while (!todo.empty() && !free_remote.empty()) {
      comm.send(free_remote.front(), SweepTag::assign, assign_message(todo.front(), ledger.sweep.runs[todo.front()].id));
      free_remote.pop_front();
      todo.pop_front();
      ++remote_running;
      busy = true;
    }
    for (auto& [index, f] : local.reap()) {
      record(index, f);
      busy = true;
    }
    int from = 0;
    SweepTag tag{};
    std::string bytes;
    while (comm.poll(from, tag, bytes)) {
      busy = true;
      if (tag == SweepTag::ready) {
        free_remote.push_back(from);
      } else if (tag == SweepTag::result) {
        const json m = json::parse(bytes);
        FinishedRun f{record_from_json(m.at("record")), m.at("summary").get<std::string>()};
        --remote_running;
        free_remote.push_back(from);
        record(m.at("index").get<std::size_t>(), f);
      }
    }
    if (todo.empty() && local.idle() && remote_running == 0) break;
    progress.tick(local.running() + remote_running);
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (g_sweep_signal != 0) return false;
  for (int r = 1; r < comm.size(); ++r) comm.send(r, SweepTag::stop, "");
  return true;
}

bool work(const RunSettings& settings, int jobs, SweepComm& comm) {
  LocalRuns local(settings, jobs);
  for (int k = 0; k < jobs; ++k) comm.send(0, SweepTag::ready, "");
  bool stop = false;
  while (g_sweep_signal == 0) {
    bool busy = false;
    int from = 0;
    SweepTag tag{};
    std::string bytes;
    while (comm.poll(from, tag, bytes)) {
      busy = true;
      if (tag == SweepTag::stop) stop = true;
      if (tag == SweepTag::abort) {
        local.stop_all();
        std::_Exit(kExitFailed);
      }
      if (tag == SweepTag::assign) {
        const json m = json::parse(bytes);
        local.start(m.at("index").get<std::size_t>(), m.at("id").get<std::string>());
      }
    }
    for (auto& [index, f] : local.reap()) {
      comm.send(0, SweepTag::result, result_message(index, f));
      busy = true;
    }
    if (stop && local.idle()) return true;
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  local.stop_all();
  return false;
}

}  // namespace thermodem
