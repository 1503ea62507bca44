# bash completion of roughgas(1): commands, each command's options, and
# directories or files where an option takes one. Installed as
# share/bash-completion/completions/roughgas (loaded on first use).
# shellcheck shell=bash

_roughgas_run_opts="--N --phi --e --beta --mu --visco --kappa --shear --seed --T0 --theta0 --warmup
    --collisions --sample-every --rescale --cell --profile-bins
    --snapshot-every --trajectory-every --trajectory --tc --collapse-factor --flow-stop --species --poly --from --out --force --resume
    --checkpoint-every --quiet --progress-every --help"

_roughgas()
{
    local cur prev cmd opts
    COMPREPLY=()
    cur=${COMP_WORDS[COMP_CWORD]}
    prev=${COMP_WORDS[COMP_CWORD - 1]}
    if [ "$COMP_CWORD" -eq 1 ]; then
        COMPREPLY=($(compgen -W "run check bench sweep collect analyse paper
            report help --help --version" -- "$cur"))
        return 0
    fi
    cmd=${COMP_WORDS[1]}
    # an option's value: a directory, a file, or nothing to offer
    case $prev in
    --out | --resume | --plots)
        COMPREPLY=($(compgen -d -- "$cur"))
        return 0
        ;;
    --from)
        COMPREPLY=($(compgen -f -X '!*.xyz' -- "$cur") $(compgen -d -- "$cur"))
        return 0
        ;;
    --trajectory)
        COMPREPLY=($(compgen -f -X '!*.h5' -- "$cur") $(compgen -d -- "$cur"))
        return 0
        ;;
    --table)
        COMPREPLY=($(compgen -f -- "$cur"))
        return 0
        ;;
    --case)
        COMPREPLY=($(compgen -W "a b c d e f g" -- "$cur"))
        return 0
        ;;
    --study)
        COMPREPLY=($(compgen -W "friction hcs" -- "$cur"))
        return 0
        ;;
    --rescale | --force | --quiet)
        [ "$cmd" = run ] && COMPREPLY=($(compgen -W "0 1" -- "$cur"))
        [ "$cmd" = run ] && return 0
        ;;
    --poly)
        [ "$cmd" = run ] && COMPREPLY=($(compgen -W "lognormal: uniform:" -- "$cur"))
        [ "$cmd" = run ] && compopt -o nospace 2>/dev/null
        [ "$cmd" = run ] && return 0
        ;;
    --N | --phi | --e | --beta | --mu | --visco | --kappa | --shear | --seed | --T0 | --theta0 | --warmup | \
        --collisions | --sample-every | --cell | --profile-bins | \
        --snapshot-every | --trajectory-every | --tc | --collapse-factor | --flow-stop | --checkpoint-every | --species | \
        --progress-every | --jobs | --shard | --name-by | --runs | --scale | --samples | \
        --cells)
        return 0
        ;;
    esac
    case $cmd in
    run)
        opts=$_roughgas_run_opts
        ;;
    sweep)
        opts="--out --table --name-by --jobs --shard --progress-every --quiet
            --dry-run --help $(echo "$_roughgas_run_opts" |
                sed 's/--out//; s/--force//; s/--resume//; s/--quiet//;
                     s/--help//; s/--progress-every//')"
        ;;
    collect) opts="--out --help" ;;
    analyse) opts="--out --force --cells --shear --kappa --help" ;;
    paper)
        opts="--study --quick --full --tails --out --jobs --N --warmup --collisions --seed
            --shard --plots --dry-run --quiet --help"
        ;;
    bench)
        opts="--case --runs --scale --cell --nlist --json --scaling --sizes --warmup --instructions --analysis --memory --samples
            --help"
        ;;
    check | report) opts="--help" ;;
    *) return 0 ;;
    esac
    if [[ $cur == -* ]]; then
        COMPREPLY=($(compgen -W "$opts" -- "$cur"))
    elif [ "$cmd" = run ]; then
        COMPREPLY=($(compgen -f -X '!*.ini' -- "$cur") $(compgen -d -- "$cur"))
    else
        COMPREPLY=($(compgen -d -- "$cur"))
        [ "$cmd" = analyse ] && COMPREPLY+=($(compgen -f -X '!*.xyz' -- "$cur"))
    fi
    return 0
}
complete -F _roughgas roughgas
