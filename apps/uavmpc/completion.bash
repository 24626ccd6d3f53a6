# bash completion for uavmpc (installed as share/bash-completion/completions/uavmpc).
# Subcommands and options are read from `uavmpc --help` and `uavmpc SUB --help`, so they follow the
# installed tool; file arguments complete to files (scenarios: *.yaml, *.yml).
_uavmpc() {
  local cur prev sub i
  cur="${COMP_WORDS[COMP_CWORD]}"
  prev="${COMP_WORDS[COMP_CWORD-1]}"
  sub=""
  for ((i = 1; i < COMP_CWORD; i++)); do
    case "${COMP_WORDS[i]}" in
      -*) ;;
      *) sub="${COMP_WORDS[i]}"; break ;;
    esac
  done
  local tool="${COMP_WORDS[0]}"
  if [[ -z "$sub" ]]; then
    local subs
    subs=$("$tool" --help 2>/dev/null | awk '/^Subcommands:/{on=1; next} on && /^  [a-z]/{print $1} on && /^$/{on=0}')
    COMPREPLY=($(compgen -W "$subs --help --version" -- "$cur"))
    return 0
  fi
  case "$prev" in
    -o|--output|--summary|--sweep-file|--uncertain-file|--from-csv)
      COMPREPLY=($(compgen -f -- "$cur"))
      return 0 ;;
  esac
  if [[ "$cur" == -* ]]; then
    local opts
    opts=$("$tool" "$sub" --help 2>/dev/null | grep -oE '(^|[ ,])--?[A-Za-z][-A-Za-z0-9]*' | tr -d ' ,' | sort -u)
    COMPREPLY=($(compgen -W "$opts" -- "$cur"))
    return 0
  fi
  COMPREPLY=($(compgen -f -X '!*.@(yaml|yml|csv|json)' -- "$cur") $(compgen -d -- "$cur"))
  return 0
}
shopt -s extglob
complete -o filenames -F _uavmpc uavmpc
