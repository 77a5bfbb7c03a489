#!/usr/bin/env bash
# docs_references: every `*.md` file a source, config, test, script or document of the repository
# names must exist (relative to the repository root or to the referencing file), and a `#section`
# after it must be a heading of that file (GitHub's anchor rules). Catches references to notes that
# are not part of the repository and sections that were renamed.
# Usage: tests/docs_references_test.sh <repository root>
# Not references: paths the program writes (after --md / --md-summary, or joined onto a variable
# or a path expression: `$dir/x.md`, `out / "x.md"`; anything under `results/`, the default --out).
#        tests/docs_references_test.sh --self-test <scratch dir>   (the checker fails when it should)
set -euo pipefail
if [[ ${1:-} == --self-test ]]; then
  scratch=${2:?usage: docs_references_test.sh --self-test <scratch dir>}
  self=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")
  rm -rf "$scratch" && mkdir -p "$scratch/good/docs" "$scratch/good/src"
  printf '# Guide\n\nSee [the top](guide.md#guide).\n\n## Sign of L\n\n## Sign of L\n' > "$scratch/good/docs/guide.md"
  cat > "$scratch/good/src/a.h" <<'END'
// See docs/guide.md#sign-of-l and docs/guide.md#sign-of-l-1 (a repeated heading).
// Not references: paper_repro verify --md results/verify.md; slurp(out / "summary.md"); $dir/x.md; expect_file results/paper.md
END
  printf 'See [the guide](docs/guide.md#guide).\n' > "$scratch/good/README.md"
  "$self" "$scratch/good" > /dev/null || { echo "FAIL: self-test: a correct tree was rejected" >&2; exit 1; }
  cp -r "$scratch/good" "$scratch/missing" && echo '// METHODS.md §12' >> "$scratch/missing/src/a.h"
  cp -r "$scratch/good" "$scratch/anchor" && echo '// docs/guide.md#sign-of-m' >> "$scratch/anchor/src/a.h"
  for broken in missing anchor; do
    if "$self" "$scratch/$broken" 2> "$scratch/$broken.err"; then
      echo "FAIL: self-test: a broken reference ($broken) was accepted" >&2
      exit 1
    fi
    grep -q "src/a.h:3:" "$scratch/$broken.err" || { echo "FAIL: self-test: $broken not reported" >&2; exit 1; }
  done
  echo "docs references self-test ok"
  exit 0
fi
root=${1:?usage: docs_references_test.sh <repository root>}
cd "$root"

scan=()
for item in README.md CMakeLists.txt src paper_repro experiments tests scripts docs cmake manifests figures; do
  [[ -e "$item" ]] && scan+=("$item")
done
[[ ${#scan[@]} -gt 0 ]] || { echo "FAIL: nothing to scan under $root" >&2; exit 1; }

# -I skips binary files (fuzz inputs); -l lists files that mention ".md" at all. This script is
# left out: its self-test fixtures are broken references on purpose.
mapfile -t files < <(grep -rIl --exclude-dir=.git --exclude=docs_references_test.sh -e '\.md' "${scan[@]}" | sort)

perl -CSD -Mutf8 -e '
  use strict; use warnings;
  use File::Basename qw(dirname);
  my %slugs;  # file -> {anchor => 1}
  sub slugs_of {
    my ($path) = @_;
    return $slugs{$path} if $slugs{$path};
    my %seen; my %anchors;
    open(my $fh, "<:encoding(UTF-8)", $path) or die "cannot read $path\n";
    my $fence = 0;
    while (my $line = <$fh>) {
      if ($line =~ /^\s*(```|~~~)/) { $fence = !$fence; next; }
      next if $fence;
      next unless $line =~ /^ {0,3}#{1,6}\s+(.*?)\s*#*\s*$/;
      my $slug = lc $1;
      $slug =~ s/[^\w\- ]//g;   # GitHub: drop punctuation, keep letters, digits, _ and -
      $slug =~ s/ /-/g;
      my $unique = $seen{$slug}++ ? "$slug-" . ($seen{$slug} - 1) : $slug;
      $anchors{$unique} = 1;
    }
    close $fh;
    return $slugs{$path} = \%anchors;
  }
  my ($checked, @bad) = (0);
  for my $file (@ARGV) {
    open(my $fh, "<:encoding(UTF-8)", $file) or die "cannot read $file\n";
    my $n = 0;
    while (my $line = <$fh>) {
      ++$n;
      while ($line =~ m{(?<![\w\$./{}<>*-])((?:\.\.?/)*[A-Za-z0-9_][\w./-]*\.md)(\#[\w-]+)?(?!\.?\w)}g) {
        my ($target, $anchor) = ($1, $2);
        my $before = substr($line, 0, $-[1]);
        next if $before =~ /--md(?:-summary)?\s+["\x27]?$/;  # an output file of verify
        next if $before =~ m{/\s*"$};                         # a path expression: out / "x.md"
        next if $target =~ m{^results/};                      # under the default --out folder
        ++$checked;
        my @candidates = ($target, dirname($file) . "/" . $target);
        my ($found) = grep { -f $_ } @candidates;
        if (!defined $found) {
          push @bad, "$file:$n: $target: no such file in the repository";
          next;
        }
        next unless defined $anchor;
        my $name = substr($anchor, 1);
        push @bad, "$file:$n: $target$anchor: $found has no heading with anchor \"$name\""
          unless slugs_of($found)->{$name};
      }
    }
    close $fh;
  }
  if (@bad) {
    print STDERR "FAIL: $_\n" for @bad;
    printf STDERR "%d of %d .md references are broken\n", scalar(@bad), $checked;
    exit 1;
  }
  die "FAIL: no .md reference found; is the root right?\n" if $checked == 0;
  print "docs references ok: $checked references in ", scalar(@ARGV), " files\n";
' "${files[@]}"
