#include "eval/experiment/slurm.h"

#include <filesystem>
#include <stdexcept>

#include "common/file_io.h"
#include "eval/experiment/output_paths.h"

namespace ffd::eval {

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::string> EmitSlurm(const SlurmOptions& o, const std::string& dir) {
  if (o.shards < 1 || o.jobs < 1)
    throw std::invalid_argument("--emit-slurm: shards and -j must be >= 1, got " +
                                std::to_string(o.shards) + " and " + std::to_string(o.jobs));
  const std::string name = SanitizeName(o.job_name);
  std::string header =
      "#!/bin/bash\n#SBATCH --job-name=" + name + "\n#SBATCH --time=" + o.time_limit + "\n";
  if (!o.partition.empty()) header += "#SBATCH --partition=" + SanitizeName(o.partition) + "\n";
  const std::string logs = ShellQuote(o.out_dir + "/slurm");
  const std::string array =
      header + "#SBATCH --array=0-" + std::to_string(o.shards - 1) +
      "\n#SBATCH --cpus-per-task=" + std::to_string(o.jobs) + "\n#SBATCH --output=" + o.out_dir +
      "/slurm/shard-%a.log\n" + "set -euo pipefail\n" +
      "# One shard per array task; a requeued task resumes its results.\n" + "exec " +
      ShellQuote(o.ffdtb) + " sweep " + ShellQuote(o.sweep_file) +
      " --shard \"${SLURM_ARRAY_TASK_ID}/" + std::to_string(o.shards) + "\" -j " +
      std::to_string(o.jobs) + " --no-merge --out " + ShellQuote(o.out_dir) + "\n";
  const std::string merge = header + "#SBATCH --cpus-per-task=1\n#SBATCH --output=" + o.out_dir +
                            "/slurm/merge.log\nset -euo pipefail\nexec " + ShellQuote(o.ffdtb) +
                            " sweep " + ShellQuote(o.sweep_file) + " --merge-only --out " +
                            ShellQuote(o.out_dir) + "\n";
  const std::string array_path = SafeJoin(dir, "sweep_array.sbatch");
  const std::string merge_path = SafeJoin(dir, "sweep_merge.sbatch");
  const std::string submit =
      "#!/bin/bash\n# Queues the shard array, then the merge once every shard succeeded.\n"
      "set -euo pipefail\nmkdir -p " +
      logs + "\narray_id=$(sbatch --parsable " + ShellQuote(array_path) +
      ")\nsbatch --dependency=afterok:\"${array_id%%;*}\" " + ShellQuote(merge_path) +
      "\necho \"queued array ${array_id} and its merge\"\n";
  const std::string submit_path = SafeJoin(dir, "submit.sh");
  EnsureDirectory(dir);
  WriteFileAtomic(array_path, array);
  WriteFileAtomic(merge_path, merge);
  WriteFileAtomic(submit_path, submit);
  std::filesystem::permissions(submit_path, std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add);
  return {array_path, merge_path, submit_path};
}

}  // namespace ffd::eval
