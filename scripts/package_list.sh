# Sourced by setup.sh and check_setup_list.sh: read_package_list FILE... prints the packages
# of the list files (comments and blank lines dropped), one per line.
read_package_list() {
  sed -e 's/#.*//' "$@" | tr -s ' \t' '\n\n' | sed '/^$/d'
}
